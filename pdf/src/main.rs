//! `monolayer-pdf FILE.svg|FOLDER …`: a PDF beside every figure named (docs/figures.md, *PDF*).

use std::path::PathBuf;
use std::process::ExitCode;

use monolayer_pdf::{svgs_in, write_pdf_beside, Fonts};

const USAGE: &str = "usage: monolayer-pdf FILE.svg|FOLDER ...\n\
    writes FILE.pdf beside every SVG named and every .svg directly in every folder named, at the \
    physical size the SVG declares, its text in an embedded font";

fn main() -> ExitCode {
    let args: Vec<PathBuf> = std::env::args_os().skip(1).map(PathBuf::from).collect();
    if args.is_empty() || args.iter().any(|a| a.as_os_str() == "-h" || a.as_os_str() == "--help") {
        eprintln!("{USAGE}");
        return if args.is_empty() { ExitCode::from(2) } else { ExitCode::SUCCESS };
    }
    // Every input and the font are checked before the first PDF is written.
    let prepared = svgs_in(&args).and_then(|svgs| Ok((svgs, Fonts::system()?)));
    let (svgs, fonts) = match prepared {
        Ok(p) => p,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::FAILURE;
        }
    };
    if svgs.is_empty() {
        eprintln!(
            "error: no .svg file in {}",
            args.iter().map(|a| a.display().to_string()).collect::<Vec<_>>().join(", ")
        );
        return ExitCode::FAILURE;
    }
    let mut failed = 0;
    for svg in &svgs {
        match write_pdf_beside(svg, &fonts) {
            Ok(pdf) => println!("{} ({})", pdf.display(), fonts.family()),
            Err(e) => {
                eprintln!("error: {e}");
                failed += 1;
            }
        }
    }
    if failed > 0 {
        eprintln!("{failed} of {} figures have no PDF", svgs.len());
        return ExitCode::FAILURE;
    }
    ExitCode::SUCCESS
}
