//! PDF beside SVG: the suite's figures as a journal takes them.
//!
//! A figure's SVG carries its physical size (`width="7in"`, docs/figures.md); its PDF is one page
//! of that size, the plot as vector paths, the text as text in an embedded, subsetted font. The
//! figures name the generic family `sans-serif`; it is resolved to the first of
//! [`SANS_SERIF_FAMILIES`] installed on this machine, so a PDF names its font and two machines
//! with the same font give the same page.
//!
//! The PDF's document information names the figure and, read from the CSV beside the SVG, the
//! suite's provenance of it (producer, preset, crate version, git revision). The same SVG, fonts
//! and CSV give the same bytes: the writer records no date and orders its objects as it meets them.
//!
//! This crate is apart from the engine so that the engine's build does not carry the font and
//! PDF stack: `cargo run --release -p monolayer-pdf -- figures` (or `just pdf`).

use std::fmt;
use std::path::{Path, PathBuf};

use krilla::geom::Size;
use krilla::metadata::Metadata;
use krilla::page::PageSettings;
use krilla::Document;
use krilla_svg::{SurfaceExt, SvgSettings};

/// The families tried for `sans-serif`, in order.
pub const SANS_SERIF_FAMILIES: &[&str] = &["DejaVu Sans", "Liberation Sans", "Arial", "Helvetica", "Noto Sans"];

/// PostScript points per CSS pixel: the SVG's user unit is 1/96 in, the PDF's 1/72 in.
const PT_PER_PX: f32 = 72.0 / 96.0;

/// Why a figure has no PDF.
#[derive(Debug)]
pub enum PdfError {
    /// None of [`SANS_SERIF_FAMILIES`] is installed.
    NoFont,
    /// The SVG's root element does not give `width` and `height` in a physical unit.
    NoPhysicalSize {
        /// The SVG.
        path: PathBuf,
        /// What its root element says (or that it says nothing).
        found: String,
    },
    /// The file could not be read or parsed as SVG.
    Svg {
        /// The SVG.
        path: PathBuf,
        /// The reader's or parser's message.
        message: String,
    },
    /// The converter failed.
    Conversion {
        /// The SVG.
        path: PathBuf,
        /// The converter's message.
        message: String,
    },
    /// The PDF could not be written.
    Write {
        /// The PDF it was to be.
        path: PathBuf,
        /// The system's message.
        message: String,
    },
}

impl fmt::Display for PdfError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            PdfError::NoFont => write!(
                f,
                "no sans-serif font for the figures' text: none of {} is installed (on Debian: \
                 apt-get install fonts-dejavu-core)",
                SANS_SERIF_FAMILIES.join(", ")
            ),
            PdfError::NoPhysicalSize { path, found } => write!(
                f,
                "{}: the SVG has no physical size (its root element's width and height must be \
                 in in, cm, mm, pt or pc; found {found})",
                path.display()
            ),
            PdfError::Svg { path, message } => write!(f, "{}: not a readable SVG: {message}", path.display()),
            PdfError::Conversion { path, message } => {
                write!(f, "{}: the conversion to PDF failed: {message}", path.display())
            }
            PdfError::Write { path, message } => write!(f, "{}: cannot write the PDF: {message}", path.display()),
        }
    }
}

impl std::error::Error for PdfError {}

/// The fonts the figures' text is set in: this machine's, with `sans-serif` resolved.
pub struct Fonts {
    options: usvg::Options<'static>,
    family: String,
}

impl Fonts {
    /// Loads this machine's fonts and resolves `sans-serif` to the first installed family of
    /// [`SANS_SERIF_FAMILIES`].
    pub fn system() -> Result<Fonts, PdfError> {
        let mut options = usvg::Options::default();
        let db = options.fontdb_mut();
        db.load_system_fonts();
        let installed = |family: &str| db.faces().any(|face| face.families.iter().any(|(name, _)| name == family));
        let family = SANS_SERIF_FAMILIES.iter().find(|f| installed(f)).ok_or(PdfError::NoFont)?.to_string();
        db.set_sans_serif_family(family.clone());
        Ok(Fonts { options, family })
    }

    /// The family `sans-serif` is set in.
    pub fn family(&self) -> &str {
        &self.family
    }
}

/// A page's size in PostScript points (1/72 in).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PageSize {
    /// Width.
    pub width_pt: f32,
    /// Height.
    pub height_pt: f32,
}

/// One length of the root element in points, if it is in a physical unit.
fn physical_length(value: &str) -> Option<f32> {
    let units: [(&str, f32); 5] = [("in", 72.0), ("cm", 72.0 / 2.54), ("mm", 72.0 / 25.4), ("pt", 1.0), ("pc", 12.0)];
    units.iter().find_map(|(unit, pt)| value.strip_suffix(unit)?.trim().parse::<f32>().ok().map(|v| v * pt))
}

/// The value of attribute `name` in the tag `tag`.
fn attribute<'a>(tag: &'a str, name: &str) -> Option<&'a str> {
    let start = tag.find(&format!(" {name}=\""))? + name.len() + 3;
    let len = tag[start..].find('"')?;
    Some(&tag[start..start + len])
}

/// The physical size an SVG's root element declares.
pub fn physical_size(svg: &str, path: &Path) -> Result<PageSize, PdfError> {
    let missing = |found: String| PdfError::NoPhysicalSize { path: path.to_path_buf(), found };
    let open = svg.find("<svg").ok_or_else(|| missing("no <svg> element".into()))?;
    let tag = &svg[open..open + svg[open..].find('>').ok_or_else(|| missing("an unclosed <svg> tag".into()))?];
    let (w, h) = (attribute(tag, "width"), attribute(tag, "height"));
    match (w.and_then(physical_length), h.and_then(physical_length)) {
        (Some(width_pt), Some(height_pt)) if width_pt > 0.0 && height_pt > 0.0 => Ok(PageSize { width_pt, height_pt }),
        _ => Err(missing(format!("width {:?}, height {:?}", w.unwrap_or("unset"), h.unwrap_or("unset")))),
    }
}

/// What the PDF's document information says of the figure.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct FigureInfo {
    /// The figure's name (the SVG's file stem), the PDF's title.
    pub title: String,
    /// The suite's provenance of the figure in one line, the PDF's subject; empty if unknown.
    pub provenance: String,
}

impl FigureInfo {
    /// The figure at `svg_path`: its file stem, and the provenance in the `#` header of its table
    /// beside it (docs/data.md): `STEM.csv`, else the first `STEM_*.csv` by name (a figure's
    /// tables share one provenance). Empty provenance if there is none that parses.
    pub fn of(svg_path: &Path) -> FigureInfo {
        let title = svg_path.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
        let exact = svg_path.with_extension("csv");
        let table = if exact.is_file() {
            Some(exact)
        } else {
            let folder = svg_path.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."));
            let prefix = format!("{title}_");
            let mut tables: Vec<PathBuf> = std::fs::read_dir(folder)
                .into_iter()
                .flatten()
                .filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|p| {
                    let name = p.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
                    name.starts_with(&prefix) && name.ends_with(".csv")
                })
                .collect();
            tables.sort();
            tables.into_iter().next()
        };
        let csv = table.and_then(|t| std::fs::read_to_string(t).ok()).unwrap_or_default();
        FigureInfo { title, provenance: provenance_line(&csv).unwrap_or_default() }
    }
}

/// The provenance in a suite CSV's `#` header (docs/data.md) as one line: producer, preset, crate
/// version and git revision.
fn provenance_line(csv: &str) -> Option<String> {
    let header: String = csv.lines().map_while(|l| l.strip_prefix('#')).collect::<Vec<_>>().join("\n");
    let json: serde_json::Value = serde_json::from_str(&header).ok()?;
    let field = |value: &serde_json::Value| value.as_str().map(str::to_owned);
    let producer = field(&json["producer"])?;
    let preset = field(&json["parameters"]["preset"]).map(|p| format!(", preset {p}")).unwrap_or_default();
    let version = field(&json["crate_version"]).unwrap_or_else(|| "?".into());
    let git = field(&json["git_revision"]).unwrap_or_else(|| "?".into());
    Some(format!("{producer}{preset}; monolayer {version}, git {git}"))
}

/// The PDF of one figure, at the physical size its SVG declares.
pub fn svg_to_pdf(svg: &str, path: &Path, fonts: &Fonts, info: &FigureInfo) -> Result<Vec<u8>, PdfError> {
    let declared = physical_size(svg, path)?;
    let tree = usvg::Tree::from_str(svg, &fonts.options)
        .map_err(|e| PdfError::Svg { path: path.to_path_buf(), message: e.to_string() })?;
    let conversion = |message: String| PdfError::Conversion { path: path.to_path_buf(), message };
    // usvg reads `width="7in"` as 672 CSS pixels; the page is that many points times 72/96 (504 pt),
    // which is the size the root element declares.
    let (w, h) = (tree.size().width() * PT_PER_PX, tree.size().height() * PT_PER_PX);
    if (w - declared.width_pt).abs() > 0.01 || (h - declared.height_pt).abs() > 0.01 {
        return Err(conversion(format!(
            "the parser sizes the page {w} x {h} pt, the root element {} x {} pt",
            declared.width_pt, declared.height_pt
        )));
    }
    let page_size = Size::from_wh(w, h).ok_or_else(|| conversion(format!("a page of {w} x {h} pt")))?;
    let mut document = Document::new();
    let mut metadata = Metadata::new()
        .title(info.title.clone())
        .producer(format!("monolayer-pdf {} (krilla)", env!("CARGO_PKG_VERSION")));
    if !info.provenance.is_empty() {
        metadata = metadata.description(info.provenance.clone());
    }
    document.set_metadata(metadata);
    let mut page = document.start_page_with(PageSettings::new(page_size));
    let mut surface = page.surface();
    let drawn = surface.draw_svg(&tree, page_size, SvgSettings::default());
    surface.finish();
    page.finish();
    drawn.ok_or_else(|| conversion("the SVG could not be drawn".into()))?;
    document.finish().map_err(|e| conversion(format!("{e:?}")))
}

/// Writes `PATH.pdf` beside the SVG at `svg_path` and returns the PDF's path. The PDF is written
/// to a temporary file beside it and renamed, so a failure leaves no half file.
pub fn write_pdf_beside(svg_path: &Path, fonts: &Fonts) -> Result<PathBuf, PdfError> {
    let svg = std::fs::read_to_string(svg_path)
        .map_err(|e| PdfError::Svg { path: svg_path.to_path_buf(), message: e.to_string() })?;
    let pdf = svg_to_pdf(&svg, svg_path, fonts, &FigureInfo::of(svg_path))?;
    let out = svg_path.with_extension("pdf");
    let temporary = svg_path.with_extension("pdf.partial");
    let write_error = |e: std::io::Error| PdfError::Write { path: out.clone(), message: e.to_string() };
    if let Err(e) = std::fs::write(&temporary, &pdf).and_then(|()| std::fs::rename(&temporary, &out)) {
        let _ = std::fs::remove_file(&temporary);
        return Err(write_error(e));
    }
    Ok(out)
}

/// The SVGs named: files as given, folders by the `.svg` files directly in them, sorted.
pub fn svgs_in(paths: &[PathBuf]) -> Result<Vec<PathBuf>, PdfError> {
    let mut out = Vec::new();
    for path in paths {
        if path.is_dir() {
            let entries =
                std::fs::read_dir(path).map_err(|e| PdfError::Svg { path: path.clone(), message: e.to_string() })?;
            let mut found: Vec<PathBuf> = entries
                .filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|p| p.extension().is_some_and(|x| x == "svg"))
                .collect();
            found.sort();
            out.extend(found);
        } else if path.extension().is_some_and(|x| x == "svg") && path.is_file() {
            out.push(path.clone());
        } else {
            let message = if path.exists() { "not an .svg file or a folder" } else { "no such file or folder" };
            return Err(PdfError::Svg { path: path.clone(), message: message.into() });
        }
    }
    Ok(out)
}
