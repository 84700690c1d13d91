//! Rows of a sweep as a Parquet file: one flat column per value (no nested types, so that
//! pandas, polars and DuckDB read them as plain columns), every column optional (null where a
//! value does not apply, e.g. the peak torque of an unreachable run), one row group per file,
//! uncompressed (a chunk of 100 rows is a few tens of kB).

use std::fs::File;
use std::path::Path;
use std::sync::Arc;

use crate::sweep::error::SweepError;

use parquet::basic::{LogicalType, Repetition, Type as PhysicalType};
use parquet::column::writer::ColumnWriter;
use parquet::data_type::ByteArray;
use parquet::file::properties::WriterProperties;
use parquet::file::reader::{FileReader, SerializedFileReader};
use parquet::file::writer::SerializedFileWriter;
use parquet::record::Field;
use parquet::schema::types::Type;

/// The values of one column.
#[derive(Clone, Debug, PartialEq)]
pub enum Values {
    /// 64-bit floats (SI units).
    F64(Vec<Option<f64>>),
    /// 64-bit integers (counts, indices).
    I64(Vec<Option<i64>>),
    /// UTF-8 strings.
    Str(Vec<Option<String>>),
}

impl Values {
    fn len(&self) -> usize {
        match self {
            Values::F64(v) => v.len(),
            Values::I64(v) => v.len(),
            Values::Str(v) => v.len(),
        }
    }
}

/// A table: named columns of equal length.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Table {
    /// Column names and values, in file order.
    pub columns: Vec<(String, Values)>,
}

fn parquet_error(path: &Path, source: parquet::errors::ParquetError) -> SweepError {
    SweepError::Parquet {
        file: path.to_owned(),
        source,
    }
}

fn io_error(path: &Path, source: std::io::Error) -> SweepError {
    SweepError::Io {
        file: path.to_owned(),
        source,
    }
}

/// Definition levels of an optional column (1 present, 0 null) and its present values.
fn split<T: Clone>(values: &[Option<T>]) -> (Vec<T>, Vec<i16>) {
    let defs = values.iter().map(|v| i16::from(v.is_some())).collect();
    (values.iter().flatten().cloned().collect(), defs)
}

impl Table {
    /// Number of rows (0 without columns).
    pub fn rows(&self) -> usize {
        self.columns.first().map_or(0, |(_, v)| v.len())
    }

    /// The column named `name`.
    pub fn column(&self, name: &str) -> Option<&Values> {
        self.columns.iter().find(|(n, _)| n == name).map(|(_, v)| v)
    }

    /// Appends the rows of `other`, whose columns must be the same.
    pub fn append(&mut self, other: Table) -> Result<(), SweepError> {
        if self.columns.is_empty() {
            *self = other;
            return Ok(());
        }
        let names = |t: &Table| t.columns.iter().map(|(n, _)| n.clone()).collect::<Vec<_>>();
        if names(self) != names(&other) {
            return Err(SweepError::Columns);
        }
        for ((_, a), (_, b)) in self.columns.iter_mut().zip(other.columns) {
            match (a, b) {
                (Values::F64(a), Values::F64(b)) => a.extend(b),
                (Values::I64(a), Values::I64(b)) => a.extend(b),
                (Values::Str(a), Values::Str(b)) => a.extend(b),
                _ => return Err(SweepError::ColumnTypes),
            }
        }
        Ok(())
    }

    /// Writes the table to `path` as one Parquet row group.
    pub fn write_parquet(&self, path: &Path) -> Result<(), SweepError> {
        let fail = |e: parquet::errors::ParquetError| parquet_error(path, e);
        let fields = self
            .columns
            .iter()
            .map(|(name, values)| {
                let physical = match values {
                    Values::F64(_) => PhysicalType::DOUBLE,
                    Values::I64(_) => PhysicalType::INT64,
                    Values::Str(_) => PhysicalType::BYTE_ARRAY,
                };
                let logical = matches!(values, Values::Str(_)).then_some(LogicalType::String);
                Type::primitive_type_builder(name, physical)
                    .with_repetition(Repetition::OPTIONAL)
                    .with_logical_type(logical)
                    .build()
                    .map(Arc::new)
            })
            .collect::<Result<Vec<_>, _>>()
            .map_err(fail)?;
        let schema = Type::group_type_builder("sweep_row")
            .with_fields(fields)
            .build()
            .map_err(fail)?;
        let file = File::create(path).map_err(|e| io_error(path, e))?;
        let props = Arc::new(WriterProperties::builder().build());
        let mut writer = SerializedFileWriter::new(file, Arc::new(schema), props).map_err(fail)?;
        let mut group = writer.next_row_group().map_err(fail)?;
        let mut columns = self.columns.iter();
        while let Some(mut column) = group.next_column().map_err(fail)? {
            let (_, values) = columns.next().expect("one writer per schema column");
            match (column.untyped(), values) {
                (ColumnWriter::DoubleColumnWriter(w), Values::F64(v)) => {
                    let (present, defs) = split(v);
                    w.write_batch(&present, Some(&defs), None).map_err(fail)?;
                }
                (ColumnWriter::Int64ColumnWriter(w), Values::I64(v)) => {
                    let (present, defs) = split(v);
                    w.write_batch(&present, Some(&defs), None).map_err(fail)?;
                }
                (ColumnWriter::ByteArrayColumnWriter(w), Values::Str(v)) => {
                    let (present, defs) = split(v);
                    let bytes: Vec<ByteArray> = present
                        .iter()
                        .map(|s| ByteArray::from(s.as_str()))
                        .collect();
                    w.write_batch(&bytes, Some(&defs), None).map_err(fail)?;
                }
                _ => unreachable!("the schema was built from these columns"),
            }
            column.close().map_err(fail)?;
        }
        group.close().map_err(fail)?;
        writer.close().map_err(fail)?;
        Ok(())
    }

    /// Reads a file written by [`Table::write_parquet`].
    pub fn read_parquet(path: &Path) -> Result<Table, SweepError> {
        let fail = |e: parquet::errors::ParquetError| parquet_error(path, e);
        let file = File::open(path).map_err(|e| io_error(path, e))?;
        let reader = SerializedFileReader::new(file).map_err(fail)?;
        let schema = reader.metadata().file_metadata().schema_descr_ptr();
        let mut columns: Vec<(String, Values)> = schema
            .columns()
            .iter()
            .map(|c| {
                let values = match c.physical_type() {
                    PhysicalType::DOUBLE => Ok(Values::F64(Vec::new())),
                    PhysicalType::INT64 => Ok(Values::I64(Vec::new())),
                    PhysicalType::BYTE_ARRAY => Ok(Values::Str(Vec::new())),
                    other => Err(SweepError::ColumnType {
                        file: path.to_owned(),
                        found: other.to_string(),
                    }),
                };
                values.map(|v| (c.name().to_owned(), v))
            })
            .collect::<Result<_, _>>()?;
        for row in reader.get_row_iter(None).map_err(fail)? {
            let row = row.map_err(fail)?;
            for ((_, field), (_, values)) in row.get_column_iter().zip(columns.iter_mut()) {
                match (values, field) {
                    (Values::F64(v), Field::Double(x)) => v.push(Some(*x)),
                    (Values::I64(v), Field::Long(x)) => v.push(Some(*x)),
                    (Values::Str(v), Field::Str(x)) => v.push(Some(x.clone())),
                    (Values::F64(v), Field::Null) => v.push(None),
                    (Values::I64(v), Field::Null) => v.push(None),
                    (Values::Str(v), Field::Null) => v.push(None),
                    (_, other) => {
                        return Err(SweepError::Value {
                            file: path.to_owned(),
                            found: other.to_string(),
                        });
                    }
                }
            }
        }
        Ok(Table { columns })
    }
}

/// String column `name` (empty strings for nulls).
pub fn strings<'a>(table: &'a Table, name: &str) -> Vec<&'a str> {
    match table.column(name) {
        Some(Values::Str(v)) => v.iter().map(|s| s.as_deref().unwrap_or("")).collect(),
        _ => vec![""; table.rows()],
    }
}

/// Float column `name` (`None` for nulls, or when there is no such float column).
pub fn floats(table: &Table, name: &str) -> Vec<Option<f64>> {
    match table.column(name) {
        Some(Values::F64(v)) => v.clone(),
        Some(Values::I64(v)) => v.iter().map(|x| x.map(|x| x as f64)).collect(),
        _ => vec![None; table.rows()],
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_table_survives_the_round_trip_with_its_nulls() {
        let table = Table {
            columns: vec![
                (
                    "id".into(),
                    Values::Str(vec![Some("a".into()), None, Some("ü".into())]),
                ),
                ("n".into(), Values::I64(vec![Some(1), Some(-2), None])),
                (
                    "grid.gains.kp".into(),
                    Values::F64(vec![None, Some(0.5), Some(f64::MAX)]),
                ),
            ],
        };
        let dir = std::env::temp_dir().join(format!("rbd-table-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("t.parquet");
        table.write_parquet(&path).unwrap();
        assert_eq!(Table::read_parquet(&path).unwrap(), table);
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
