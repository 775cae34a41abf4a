//! Typed tables: rows are serde structs, one field a column, written as CSV by one writer.
//!
//! The header is the struct's field names in their order; each cell is its value's text as
//! Rust's `Display` writes it (`3`, `0.0000001`, `NaN`, `true`), the shortest text that reads back
//! to the same float, so a table's numbers are the model's bits; an `Option` that is `None` is an
//! empty cell. The csv crate quotes a cell that needs it. Only structs of such scalars are rows
//! (a group of columns shared by several tables may be a struct of its own, included with
//! `#[serde(flatten)]`); anything else (a nested struct, a sequence) is refused with the
//! column's name.

use serde::ser::{self, Impossible, Serialize};
use std::fmt::Display;

/// Why a row could not be written.
#[derive(Debug, thiserror::Error)]
pub enum TableError {
    /// A row is not a struct of scalars.
    #[error("{0}")]
    Shape(String),
    /// The CSV writer failed.
    #[error("writing a table: {0}")]
    Csv(#[from] csv::Error),
}

impl ser::Error for TableError {
    fn custom<T: Display>(msg: T) -> Self {
        TableError::Shape(msg.to_string())
    }
}

/// The rows as CSV text: a header line of the row type's field names, then one line per row.
/// The header comes from `R::default()` when there are no rows.
pub fn to_csv<R: Serialize + Default>(rows: &[R]) -> Result<String, TableError> {
    let header = match rows.first() {
        Some(r) => record(r)?,
        None => record(&R::default())?,
    };
    let cells = rows.iter().map(|r| Ok(record(r)?.into_iter().map(|(_, text)| text).collect()));
    write(header.into_iter().map(|(name, _)| name).collect(), cells)
}

/// A table whose columns the data decide (a sweep's swept fields, a model's energy terms): the
/// header's names, then each row's cells, already text (numbers as `Display` writes them, as in
/// [`to_csv`]), as CSV text.
pub fn records_to_csv(header: Vec<String>, rows: Vec<Vec<String>>) -> Result<String, TableError> {
    write(header, rows.into_iter().map(Ok))
}

/// The one CSV writer: header, then rows, `\n` after each line, cells quoted where needed.
fn write(
    header: Vec<String>,
    rows: impl Iterator<Item = Result<Vec<String>, TableError>>,
) -> Result<String, TableError> {
    let mut w = csv::WriterBuilder::new().terminator(csv::Terminator::Any(b'\n')).from_writer(Vec::new());
    w.write_record(&header)?;
    for r in rows {
        let r = r?;
        if r.len() != header.len() {
            return Err(TableError::Shape(format!("a row of {} cells under {} columns", r.len(), header.len())));
        }
        w.write_record(&r)?;
    }
    let bytes = w.into_inner().map_err(|e| TableError::Shape(format!("writing a table: {e}")))?;
    String::from_utf8(bytes).map_err(|e| TableError::Shape(e.to_string()))
}

/// One row's fields: name and cell text, in the struct's order.
fn record<R: Serialize>(row: &R) -> Result<Vec<(String, String)>, TableError> {
    row.serialize(Row { cells: Vec::new(), key: None })
}

/// Serializes a struct (or, for `#[serde(flatten)]`, a map of column name to value) into its
/// columns' names and texts.
struct Row {
    cells: Vec<(String, String)>,
    /// A map's key waiting for its value.
    key: Option<String>,
}

fn not_a_row(what: &str) -> TableError {
    TableError::Shape(format!("a table row is a struct of scalars, not {what}"))
}

macro_rules! refuse {
    ($($f:ident($($t:ty),*) -> $what:literal;)*) => {
        $(fn $f(self, $(_: $t),*) -> Result<Self::Ok, Self::Error> { Err(not_a_row($what)) })*
    };
}

/// The serializer methods of compound values that neither a row nor a cell is: each refused
/// with `$refuse(what)`.
macro_rules! refuse_compounds {
    ($refuse:ident) => {
        fn serialize_newtype_variant<T: ?Sized + Serialize>(
            self,
            _: &'static str,
            _: u32,
            _: &'static str,
            _: &T,
        ) -> Result<Self::Ok, TableError> {
            Err($refuse("an enum with data"))
        }
        fn serialize_seq(self, _: Option<usize>) -> Result<Self::SerializeSeq, TableError> {
            Err($refuse("a sequence"))
        }
        fn serialize_tuple(self, _: usize) -> Result<Self::SerializeTuple, TableError> {
            Err($refuse("a tuple"))
        }
        fn serialize_tuple_struct(self, _: &'static str, _: usize) -> Result<Self::SerializeTupleStruct, TableError> {
            Err($refuse("a tuple struct"))
        }
        fn serialize_tuple_variant(
            self,
            _: &'static str,
            _: u32,
            _: &'static str,
            _: usize,
        ) -> Result<Self::SerializeTupleVariant, TableError> {
            Err($refuse("an enum with data"))
        }
        fn serialize_struct_variant(
            self,
            _: &'static str,
            _: u32,
            _: &'static str,
            _: usize,
        ) -> Result<Self::SerializeStructVariant, TableError> {
            Err($refuse("an enum with data"))
        }
    };
}

impl ser::Serializer for Row {
    type Ok = Vec<(String, String)>;
    type Error = TableError;
    type SerializeSeq = Impossible<Self::Ok, TableError>;
    type SerializeTuple = Impossible<Self::Ok, TableError>;
    type SerializeTupleStruct = Impossible<Self::Ok, TableError>;
    type SerializeTupleVariant = Impossible<Self::Ok, TableError>;
    type SerializeMap = Self;
    type SerializeStruct = Self;
    type SerializeStructVariant = Impossible<Self::Ok, TableError>;

    refuse! {
        serialize_bool(bool) -> "a bool";
        serialize_i8(i8) -> "a number";
        serialize_i16(i16) -> "a number";
        serialize_i32(i32) -> "a number";
        serialize_i64(i64) -> "a number";
        serialize_u8(u8) -> "a number";
        serialize_u16(u16) -> "a number";
        serialize_u32(u32) -> "a number";
        serialize_u64(u64) -> "a number";
        serialize_f32(f32) -> "a number";
        serialize_f64(f64) -> "a number";
        serialize_char(char) -> "a character";
        serialize_str(&str) -> "a string";
        serialize_bytes(&[u8]) -> "bytes";
        serialize_none() -> "an option";
        serialize_unit() -> "a unit";
        serialize_unit_struct(&'static str) -> "a unit struct";
        serialize_unit_variant(&'static str, u32, &'static str) -> "an enum";
    }

    fn serialize_some<T: ?Sized + Serialize>(self, _: &T) -> Result<Self::Ok, TableError> {
        Err(not_a_row("an option"))
    }
    fn serialize_newtype_struct<T: ?Sized + Serialize>(self, _: &'static str, v: &T) -> Result<Self::Ok, TableError> {
        v.serialize(self)
    }
    refuse_compounds!(not_a_row);
    fn serialize_map(self, _: Option<usize>) -> Result<Self, TableError> {
        Ok(self)
    }
    fn serialize_struct(self, _: &'static str, _: usize) -> Result<Self, TableError> {
        Ok(self)
    }
}

impl Row {
    fn cell<T: ?Sized + Serialize>(&mut self, key: String, value: &T) -> Result<(), TableError> {
        let text = value.serialize(Cell).map_err(|e| TableError::Shape(format!("column {key}: {e}")))?;
        self.cells.push((key, text));
        Ok(())
    }
}

impl ser::SerializeStruct for Row {
    type Ok = Vec<(String, String)>;
    type Error = TableError;

    fn serialize_field<T: ?Sized + Serialize>(&mut self, key: &'static str, value: &T) -> Result<(), TableError> {
        self.cell(key.to_string(), value)
    }

    fn end(self) -> Result<Self::Ok, TableError> {
        Ok(self.cells)
    }
}

impl ser::SerializeMap for Row {
    type Ok = Vec<(String, String)>;
    type Error = TableError;

    fn serialize_key<T: ?Sized + Serialize>(&mut self, key: &T) -> Result<(), TableError> {
        self.key = Some(key.serialize(Cell)?);
        Ok(())
    }

    fn serialize_value<T: ?Sized + Serialize>(&mut self, value: &T) -> Result<(), TableError> {
        let key = self.key.take().ok_or_else(|| not_a_row("a map value without its key"))?;
        self.cell(key, value)
    }

    fn end(self) -> Result<Self::Ok, TableError> {
        Ok(self.cells)
    }
}

/// Serializes a scalar into its cell's text.
struct Cell;

fn not_a_cell(what: &str) -> TableError {
    TableError::Shape(format!("a table cell is a number, bool, string, unit enum or option of one, not {what}"))
}

macro_rules! display {
    ($($f:ident($t:ty);)*) => {
        $(fn $f(self, v: $t) -> Result<String, TableError> { Ok(v.to_string()) })*
    };
}

impl ser::Serializer for Cell {
    type Ok = String;
    type Error = TableError;
    type SerializeSeq = Impossible<String, TableError>;
    type SerializeTuple = Impossible<String, TableError>;
    type SerializeTupleStruct = Impossible<String, TableError>;
    type SerializeTupleVariant = Impossible<String, TableError>;
    type SerializeMap = Impossible<String, TableError>;
    type SerializeStruct = Impossible<String, TableError>;
    type SerializeStructVariant = Impossible<String, TableError>;

    display! {
        serialize_bool(bool);
        serialize_i8(i8);
        serialize_i16(i16);
        serialize_i32(i32);
        serialize_i64(i64);
        serialize_u8(u8);
        serialize_u16(u16);
        serialize_u32(u32);
        serialize_u64(u64);
        serialize_f32(f32);
        serialize_f64(f64);
        serialize_char(char);
        serialize_str(&str);
    }

    fn serialize_bytes(self, _: &[u8]) -> Result<String, TableError> {
        Err(not_a_cell("bytes"))
    }
    fn serialize_none(self) -> Result<String, TableError> {
        Ok(String::new())
    }
    fn serialize_some<T: ?Sized + Serialize>(self, v: &T) -> Result<String, TableError> {
        v.serialize(self)
    }
    fn serialize_unit(self) -> Result<String, TableError> {
        Ok(String::new())
    }
    fn serialize_unit_struct(self, _: &'static str) -> Result<String, TableError> {
        Ok(String::new())
    }
    fn serialize_unit_variant(self, _: &'static str, _: u32, variant: &'static str) -> Result<String, TableError> {
        Ok(variant.to_string())
    }
    fn serialize_newtype_struct<T: ?Sized + Serialize>(self, _: &'static str, v: &T) -> Result<String, TableError> {
        v.serialize(self)
    }
    refuse_compounds!(not_a_cell);
    fn serialize_map(self, _: Option<usize>) -> Result<Self::SerializeMap, TableError> {
        Err(not_a_cell("a map"))
    }
    fn serialize_struct(self, _: &'static str, _: usize) -> Result<Self::SerializeStruct, TableError> {
        Err(not_a_cell("a struct"))
    }
}

#[cfg(test)]
mod tests {
    use super::to_csv;
    use serde::Serialize;

    #[derive(Default, Serialize)]
    struct Obs<'a> {
        tissue: &'a str,
        qa0: f64,
        t1s: usize,
        inverted: bool,
        se: Option<f64>,
    }

    #[test]
    fn rows_are_written_as_rust_displays_them_and_quoted_where_needed() {
        let rows = [
            Obs { tissue: "disordered", qa0: 3.0, t1s: 12, inverted: false, se: Some(1e-7) },
            Obs { tissue: "Euler, Δt = 1e-3", qa0: 0.1 + 0.2, t1s: 0, inverted: true, se: None },
            Obs { tissue: "a \"b\"", qa0: f64::NAN, t1s: 1, inverted: false, se: Some(f64::INFINITY) },
        ];
        assert_eq!(
            to_csv(&rows).unwrap(),
            "tissue,qa0,t1s,inverted,se\n\
             disordered,3,12,false,0.0000001\n\
             \"Euler, Δt = 1e-3\",0.30000000000000004,0,true,\n\
             \"a \"\"b\"\"\",NaN,1,false,inf\n"
        );
        assert_eq!(to_csv::<Obs>(&[]).unwrap(), "tissue,qa0,t1s,inverted,se\n");
    }

    #[test]
    fn a_flattened_group_of_columns_stands_where_it_is_included() {
        #[derive(Default, Serialize)]
        struct Shape {
            qa0: f64,
            rho: f64,
        }
        #[derive(Default, Serialize)]
        struct SweepRow {
            side: usize,
            #[serde(flatten)]
            shape: Shape,
            t1s: u64,
        }
        let rows = [SweepRow { side: 12, shape: Shape { qa0: 3.81, rho: 0.5 }, t1s: 4 }];
        assert_eq!(to_csv(&rows).unwrap(), "side,qa0,rho,t1s\n12,3.81,0.5,4\n");
    }

    #[test]
    fn a_row_that_is_not_a_struct_of_scalars_is_refused_with_its_column() {
        #[derive(Default, Serialize)]
        struct Nested {
            qa0: f64,
            points: Vec<f64>,
        }
        let e = to_csv(&[Nested { qa0: 1.0, points: vec![1.0] }]).unwrap_err().to_string();
        assert!(e.contains("column points") && e.contains("sequence"), "{e}");
        assert!(to_csv(&[1.0f64]).unwrap_err().to_string().contains("struct of scalars"));
    }
}
