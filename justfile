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

# A PDF beside every SVG figure in DIR (and any further folders or SVGs named), at the figure's
# print size with its fonts embedded (docs/figures.md, *PDF*). The writer compiles apart from the
# engine (about 4 min 30 s the first time on 2 cores); converting all of figures/ takes under a second.
pdf +DIRS="figures figures/quick":
    cargo run --release -p monolayer-pdf -- {{DIRS}}

# Criterion benchmarks of the force kernel (medians in target/criterion).
bench:
    cargo bench --bench forces

# Instructions per 1024-cell evaluation under callgrind, against the committed budget.
kernel-budget:
    .ci/kernel_budget.sh

# A disordered initial tissue (docs/model.md §4): line-tension noise with T1s, k_p = 0, t = 1000.
disorder NX="32" NY="32" SIGMA="0.35" SEED="1":
    cargo run --release -- disorder --nx {{NX}} --ny {{NY}} --sigma {{SIGMA}} --seed {{SEED}} -o target/disorder.json

# A numerical-stability scene; without NAME, the list.
hard-case NAME="":
    cargo run --release -- hard-case {{NAME}}

# The extension studies (docs/model.md §9): the 2D transition as the tissue grows, 3D solidity as the tissue grows, the 2D barriers classed, the paper's Euler protocol against FIRE. quick (committed in figures/quick/): 44 min wall here on 2 cores shared with another job, 0.61 h of run time against the plan's 0.48 core-hours; converged, all four committed in figures/: ext_transition_2d (5.2 h of run time recorded, 1 080 runs; the plan estimates 7.0 core-hours), ext_solidity_3d (25 min), ext_barriers_2d (1.30 h of run time), ext_verbatim (93 min wall).
extensions PRESET="quick":
    cargo run --release -- figure extensions --preset {{PRESET}}

# The cost study (figures/quick/cost.svg, .csv): error vs wall time, Pareto front, presets. quick: about 40 min on 2 cores.
cost PRESET="quick":
    cargo run --release -- figure cost --preset {{PRESET}}

# The mechanics half of the cost study (figures/quick/cost_mechanics.svg, .csv): G, G_p, G_v, mean δw. quick: about 45 min on 2 cores.
cost-mechanics PRESET="quick":
    cargo run --release -- figure cost_mechanics --preset {{PRESET}}

# The runs FIGURES need at PRESET that the cache lacks, one line each, to plan.txt.
plan FIGURES PRESET="quick":
    cargo run --release -- plan {{FIGURES}} --preset {{PRESET}} -o plan.txt

# A SLURM job array for FIGURES at PRESET in slurm/ (then: bash slurm/submit.sh).
slurm FIGURES PRESET="paper":
    cargo run --release -- slurm {{FIGURES}} --preset {{PRESET}} --dir slurm

# A real SLURM on localhost (installs slurm-wlm and munge): a smoke figure's arrays vs a local build.
slurm-test FIGURE="figS10":
    .ci/slurm-test {{FIGURE}}

# Slow: σ = 0.35 on 1024 cells gives ρ ≈ 0.54 (docs/model.md §4); prints the value.
rho-check:
    cargo test --release --test suite topology::rho_of_the_paper_disordered_tissue -- --ignored --nocapture

# Every figure of the paper at the paper's scale, relaxed to convergence (preset converged), into figures/ (the committed set), then its claims report.
paper-scale:
    cargo run --release -- figure all --preset converged
    cargo run --release -- claims --preset converged

# Slow (about 30 min on 2 cores): every run of the claims tests' evidence (golden/claims-quick, golden/wrong-models-quick) recomputed from scratch and compared bit for bit, then the claims tests on it.
claims-evidence-check:
    MONOLAYER_CLAIMS_EVIDENCE=recompute cargo test --release --test suite claims::

# After a physics change: recompute the claims tests' evidence (golden/claims-quick, golden/wrong-models-quick) from scratch (about 30 min on 2 cores) and replace it; CACHE reuses the runs a cache already holds.
claims-evidence CACHE="":
    MONOLAYER_CLAIMS_EVIDENCE=write MONOLAYER_CLAIMS_CACHE={{CACHE}} cargo test --release --test suite claims::

# The paper's claims checked on a preset's runs: claims.md and claims.json beside its figures.
claims PRESET="quick":
    cargo run --release -- claims --preset {{PRESET}}

# Fig. 1 a-i at a preset (smoke, quick, converged, paper): fig1a, fig1bc, fig1de, fig1fg, fig1hi (.svg, .csv) in figures/PRESET (figures/ for converged).
fig1 PRESET="quick":
    cargo run --release -- figure fig1 --preset {{PRESET}}

# Fig. 2 (Lewis law).
fig2 PRESET="quick":
    cargo run --release -- figure fig2 --preset {{PRESET}}

# Fig. 3 (shear modulus and T1 barriers, 3D and 2D).
fig3 PRESET="quick":
    cargo run --release -- figure fig3 --preset {{PRESET}}

# Fig. S1 (tilings without and with the small-angle term).
figS1 PRESET="quick":
    cargo run --release -- figure figS1 --preset {{PRESET}}

# Fig. S2 (tilings: disordered at 3.81, ordered at 3 and 3.95).
figS2 PRESET="quick":
    cargo run --release -- figure figS2 --preset {{PRESET}}

# Fig. S3 (shape indices for k_p = 1 ... 0.001).
figS3 PRESET="quick":
    cargo run --release -- figure figS3 --preset {{PRESET}}

# Fig. S4 (shape indices for three initial disorders).
figS4 PRESET="quick":
    cargo run --release -- figure figS4 --preset {{PRESET}}

# Fig. S5 (Lewis law at 3.81, n0 vs q_a0).
figS5 PRESET="quick":
    cargo run --release -- figure figS5 --preset {{PRESET}}

# Fig. S6 (per-term shear energies and moduli).
figS6 PRESET="quick":
    cargo run --release -- figure figS6 --preset {{PRESET}}

# Fig. S7 (energy and new length after the T1).
figS7 PRESET="quick":
    cargo run --release -- figure figS7 --preset {{PRESET}}

# Fig. S8 (per-term T1 barriers).
figS8 PRESET="quick":
    cargo run --release -- figure figS8 --preset {{PRESET}}

# Fig. S9 (h0-scaled perimeter parts).
figS9 PRESET="quick":
    cargo run --release -- figure figS9 --preset {{PRESET}}

# Fig. S10 (ordered tissue mechanics).
figS10 PRESET="quick":
    cargo run --release -- figure figS10 --preset {{PRESET}}

# Every implemented figure (runs are shared through the cache).
figures PRESET="quick":
    cargo run --release -- figure all --preset {{PRESET}}

# The figures, their runs per preset and their last build.
list:
    cargo run --release -- figure --list
