# Recipes of the monolayer suite. Install just with `cargo install just`.

# List the recipes.
default:
    @just --list

# Relax a perturbed 12 x 12 honeycomb at q_a0 = QA0 with FIRE and print its energies.
demo QA0="3.0":
    cargo run --release -- honeycomb --nx 12 --ny 12 --jitter 0.05 --seed 1 -o target/demo-honeycomb.json
    cargo run --release -- relax target/demo-honeycomb.json --integrator fire --qa0 {{QA0}} -o target/demo-relaxed.json

# Run every test (what CI runs, plus formatting and lints).
test:
    cargo test --release

# Everything CI runs.
ci:
    bash .ci/run

# Criterion benchmarks of the force kernel (medians in target/criterion).
bench:
    cargo bench --bench forces

# Instructions per 1024-cell evaluation under callgrind, against the committed budget.
kernel-budget:
    .ci/kernel_budget.sh
