//! The XML of a `.vtu` being written: data arrays inline as text, or appended as zlib-compressed
//! binary blocks.

use super::Encoding;
use std::fmt::Write;

/// An array's values.
pub(super) enum Values<'a> {
    F64(&'a [f64]),
    I64(&'a [i64]),
    U8(&'a [u8]),
}

impl Values<'_> {
    fn bytes(&self) -> Vec<u8> {
        match self {
            Values::F64(v) => v.iter().flat_map(|x| x.to_le_bytes()).collect(),
            Values::I64(v) => v.iter().flat_map(|x| x.to_le_bytes()).collect(),
            Values::U8(v) => v.to_vec(),
        }
    }

    fn text(&self, components: usize) -> String {
        let mut s = String::new();
        let items: Vec<String> = match self {
            Values::F64(v) => v.iter().map(|x| x.to_string()).collect(),
            Values::I64(v) => v.iter().map(|x| x.to_string()).collect(),
            Values::U8(v) => v.iter().map(|x| x.to_string()).collect(),
        };
        for (i, v) in items.iter().enumerate() {
            let sep = if i % (6 * components) == 6 * components - 1 { '\n' } else { ' ' };
            let _ = write!(s, "{v}{sep}");
        }
        s
    }
}

/// A `.vtu` being written: the XML, and the appended binary block.
pub(super) struct Document {
    encoding: Encoding,
    pub(super) text: String,
    appended: Vec<u8>,
}

/// Bytes per compressed block (VTK's default).
const BLOCK: usize = 32 * 1024;

impl Document {
    pub(super) fn new(encoding: Encoding) -> Self {
        Self { encoding, text: String::new(), appended: Vec::new() }
    }

    pub(super) fn array(&mut self, ty: &str, name: &str, components: usize, values: Values<'_>) {
        self.data(ty, name, None, components, &values);
    }

    /// A Float64 field-data array of one tuple.
    pub(super) fn field(&mut self, name: &str, values: &[f64]) {
        self.data("Float64", name, Some(1), values.len(), &Values::F64(values));
    }

    /// A string array of one value (VTK's `String` type: the bytes, NUL-terminated).
    pub(super) fn string(&mut self, name: &str, value: &str) {
        let mut bytes = value.as_bytes().to_vec();
        bytes.push(0);
        self.data("String", name, Some(1), 1, &Values::U8(&bytes));
    }

    /// One `DataArray`: inline text, or a reference into the appended block.
    fn data(&mut self, ty: &str, name: &str, tuples: Option<usize>, components: usize, values: &Values<'_>) {
        let _ = write!(self.text, "<DataArray type=\"{ty}\" Name=\"{name}\"");
        // Field data name their tuple count (VTK's reader assumes none otherwise).
        if let Some(n) = tuples {
            let _ = write!(self.text, " NumberOfTuples=\"{n}\"");
        }
        if components > 1 {
            let _ = write!(self.text, " NumberOfComponents=\"{components}\"");
        }
        match self.encoding {
            Encoding::Ascii => {
                let _ = write!(self.text, " format=\"ascii\">\n{}\n</DataArray>\n", values.text(components));
            }
            Encoding::Binary => {
                let _ = writeln!(self.text, " format=\"appended\" offset=\"{}\"/>", self.appended.len());
                self.append(&values.bytes());
            }
        }
    }

    /// Appends one array, zlib-compressed in blocks: header `[blocks, block size, last block's
    /// size, compressed size of each]` (UInt64), then the blocks.
    fn append(&mut self, raw: &[u8]) {
        use std::io::Write as _;
        let blocks: Vec<Vec<u8>> = raw
            .chunks(BLOCK)
            .map(|chunk| {
                let mut z = flate2::write::ZlibEncoder::new(Vec::new(), flate2::Compression::default());
                z.write_all(chunk).expect("writing to memory");
                z.finish().expect("writing to memory")
            })
            .collect();
        let last = if raw.is_empty() { 0 } else { raw.len() - (blocks.len() - 1) * BLOCK };
        let mut header = vec![blocks.len() as u64, BLOCK as u64, last as u64];
        header.extend(blocks.iter().map(|b| b.len() as u64));
        for h in header {
            self.appended.extend(h.to_le_bytes());
        }
        for b in blocks {
            self.appended.extend(b);
        }
    }

    pub(super) fn finish(self) -> Vec<u8> {
        let mut out = self.text.into_bytes();
        if self.encoding == Encoding::Binary {
            out.extend(b"<AppendedData encoding=\"raw\">\n_");
            out.extend(self.appended);
            out.extend(b"\n</AppendedData>\n");
        }
        out.extend(b"</VTKFile>\n");
        out
    }
}
