//! Every committed figure as a PDF: one page of the SVG's physical size, text in embedded fonts,
//! the same bytes twice; inputs that cannot make a PDF are refused with the file named.

use std::path::{Path, PathBuf};

use monolayer_pdf::{physical_size, svg_to_pdf, svgs_in, write_pdf_beside, FigureInfo, Fonts, PdfError};

fn committed_figures() -> Vec<PathBuf> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    svgs_in(&[root.join("figures"), root.join("figures/quick")]).unwrap()
}

/// The page size the PDF declares (`/MediaBox[0 0 W H]`; the page dictionary is not compressed).
fn media_box(pdf: &[u8]) -> (f32, f32) {
    let text = String::from_utf8_lossy(pdf);
    assert_eq!(text.matches("/MediaBox").count(), 1, "one MediaBox");
    let start = text.find("/MediaBox").unwrap() + "/MediaBox".len();
    let start = start + text[start..].find('[').unwrap() + 1;
    let numbers: Vec<f32> =
        text[start..start + text[start..].find(']').unwrap()].split_whitespace().map(|n| n.parse().unwrap()).collect();
    assert_eq!(&numbers[..2], &[0.0, 0.0]);
    (numbers[2], numbers[3])
}

fn count(haystack: &[u8], needle: &[u8]) -> usize {
    haystack.windows(needle.len()).filter(|w| *w == needle).count()
}

#[test]
fn every_committed_figure_is_a_pdf_of_its_print_size_with_its_fonts_embedded() {
    let fonts = Fonts::system().expect("a sans-serif font (the test needs one of SANS_SERIF_FAMILIES)");
    let figures = committed_figures();
    assert!(figures.len() >= 30, "{} committed figures found", figures.len());
    for path in &figures {
        let svg = std::fs::read_to_string(path).unwrap();
        // Every committed figure is drawn for print (tests/suite/figures.rs checks it).
        let size = physical_size(&svg, path).unwrap_or_else(|e| panic!("{e}"));
        let info = FigureInfo::of(path);
        let pdf = svg_to_pdf(&svg, path, &fonts, &info).unwrap_or_else(|e| panic!("{e}"));
        assert!(pdf.starts_with(b"%PDF-"), "{}", path.display());
        assert_eq!(count(&pdf, b"/Type/Pages/Count 1/"), 1, "{}: one page", path.display());
        let (w, h) = media_box(&pdf);
        assert!(
            (w - size.width_pt).abs() < 0.01 && (h - size.height_pt).abs() < 0.01,
            "{}: {w} x {h} pt",
            path.display()
        );
        // Text stays text: every figure has some, and it is set in an embedded TrueType font,
        // the regular face and the bold one of the panel letters.
        assert!(svg.contains("<text"), "{}", path.display());
        assert!(count(&pdf, b"/FontFile2") >= 1, "{}: no embedded font", path.display());
        if svg.contains("font-weight=\"bold\"") {
            assert!(count(&pdf, b"/FontFile2") >= 2, "{}: the bold face is not embedded", path.display());
        }
        // Every committed figure has its table beside it, so its PDF names the preset it was
        // computed at and the code's revision.
        let preset = if path.parent().unwrap().ends_with("quick") { "preset quick" } else { "preset converged" };
        assert!(
            info.provenance.contains(preset) && info.provenance.contains("git "),
            "{}: {:?}",
            path.display(),
            info.provenance
        );
        assert!(pdf == svg_to_pdf(&svg, path, &fonts, &info).unwrap(), "{}: two conversions differ", path.display());
    }
}

#[test]
fn a_figure_in_inches_is_a_page_in_points() {
    let svg = r#"<svg width="3.4in" height="2.5cm" viewBox="0 0 340 94" xmlns="http://www.w3.org/2000/svg"><rect width="10" height="10"/></svg>"#;
    let size = physical_size(svg, Path::new("x.svg")).unwrap();
    assert!((size.width_pt - 244.8).abs() < 1e-3 && (size.height_pt - 70.866).abs() < 1e-3, "{size:?}");
}

#[test]
fn an_svg_without_a_physical_size_is_refused_with_its_name_and_what_it_says() {
    let fonts = Fonts::system().unwrap();
    for svg in [
        r#"<svg width="700" height="300" xmlns="http://www.w3.org/2000/svg"></svg>"#,
        r#"<svg viewBox="0 0 7 3" xmlns="http://www.w3.org/2000/svg"></svg>"#,
        r#"<svg width="-7in" height="3in" xmlns="http://www.w3.org/2000/svg"></svg>"#,
    ] {
        let err = svg_to_pdf(svg, Path::new("plain.svg"), &fonts, &FigureInfo::default()).unwrap_err();
        assert!(matches!(err, PdfError::NoPhysicalSize { .. }), "{err}");
        let message = err.to_string();
        assert!(
            message.starts_with("plain.svg: the SVG has no physical size") && message.contains("found width"),
            "{message}"
        );
    }
    let err = svg_to_pdf("not svg", Path::new("junk.svg"), &fonts, &FigureInfo::default()).unwrap_err();
    assert!(err.to_string().starts_with("junk.svg: the SVG has no physical size"), "{err}");
}

#[test]
fn the_pdf_is_written_beside_the_svg_and_bad_paths_are_named() {
    let dir = std::env::temp_dir().join(format!("monolayer-pdf-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let svg = dir.join("panel.svg");
    std::fs::write(
        &svg,
        r#"<svg width="3.4in" height="1in" viewBox="0 0 340 100" xmlns="http://www.w3.org/2000/svg"><text x="10" y="50" font-family="sans-serif" font-size="10">q<tspan baseline-shift="super">0</tspan></text></svg>"#,
    )
    .unwrap();
    let fonts = Fonts::system().unwrap();
    let pdf = write_pdf_beside(&svg, &fonts).unwrap();
    assert_eq!(pdf, dir.join("panel.pdf"));
    assert!(std::fs::read(&pdf).unwrap().starts_with(b"%PDF-"));
    assert!(!dir.join("panel.pdf.partial").exists());
    assert_eq!(svgs_in(std::slice::from_ref(&dir)).unwrap(), vec![svg]);

    let missing = dir.join("absent.svg");
    let err = svgs_in(&[missing]).unwrap_err().to_string();
    assert!(err.ends_with("absent.svg: not a readable SVG: no such file or folder"), "{err}");
    let err = svgs_in(&[pdf]).unwrap_err().to_string();
    assert!(err.ends_with("panel.pdf: not a readable SVG: not an .svg file or a folder"), "{err}");
    std::fs::remove_dir_all(&dir).unwrap();
}
