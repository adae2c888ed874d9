//! The sweep table as Parquet (uncompressed, one row group), written with the
//! `parquet` crate's column writer: whole numbers INT64, reals DOUBLE,
//! true/false BOOLEAN, text UTF-8 BYTE_ARRAY; every column optional (empty
//! cells are nulls).

use std::sync::Arc;

use parquet::basic::{LogicalType, Repetition, Type as Physical};
use parquet::data_type::{BoolType, ByteArray, ByteArrayType, DoubleType, Int64Type};
use parquet::errors::ParquetError;
use parquet::file::properties::WriterProperties;
use parquet::file::writer::SerializedFileWriter;
use parquet::schema::types::Type;

use crate::sweep::{Cell, Kind, Table};

/// Renders the table as a Parquet file in memory.
pub fn table_parquet(table: &Table) -> Result<Vec<u8>, ParquetError> {
    let mut fields = Vec::with_capacity(table.columns.len());
    for c in &table.columns {
        let physical = match c.kind {
            Kind::Int => Physical::INT64,
            Kind::Float => Physical::DOUBLE,
            Kind::Bool => Physical::BOOLEAN,
            Kind::Text => Physical::BYTE_ARRAY,
        };
        let mut b =
            Type::primitive_type_builder(&c.name, physical).with_repetition(Repetition::OPTIONAL);
        if c.kind == Kind::Text {
            b = b.with_logical_type(Some(LogicalType::String));
        }
        fields.push(Arc::new(b.build()?));
    }
    let schema = Arc::new(
        Type::group_type_builder("runs")
            .with_fields(fields)
            .build()?,
    );
    let props = Arc::new(WriterProperties::builder().build());
    let mut out = Vec::new();
    let mut writer = SerializedFileWriter::new(&mut out, schema, props)?;
    let mut group = writer.next_row_group()?;
    let mut columns = table.columns.iter();
    while let Some(mut w) = group.next_column()? {
        let c = columns.next().expect("one writer per column");
        let levels: Vec<i16> = c
            .cells
            .iter()
            .map(|x| i16::from(*x != Cell::Empty))
            .collect();
        match c.kind {
            Kind::Int => {
                let v: Vec<i64> = c
                    .cells
                    .iter()
                    .filter_map(|x| match x {
                        Cell::Int(i) => Some(*i),
                        _ => None,
                    })
                    .collect();
                w.typed::<Int64Type>()
                    .write_batch(&v, Some(&levels), None)?;
            }
            Kind::Float => {
                let v: Vec<f64> = c.cells.iter().filter_map(Cell::as_f64).collect();
                w.typed::<DoubleType>()
                    .write_batch(&v, Some(&levels), None)?;
            }
            Kind::Bool => {
                let v: Vec<bool> = c
                    .cells
                    .iter()
                    .filter_map(|x| match x {
                        Cell::Bool(b) => Some(*b),
                        _ => None,
                    })
                    .collect();
                w.typed::<BoolType>().write_batch(&v, Some(&levels), None)?;
            }
            Kind::Text => {
                let v: Vec<ByteArray> = c
                    .cells
                    .iter()
                    .filter_map(|x| match x {
                        Cell::Empty => None,
                        Cell::Text(s) => Some(ByteArray::from(s.as_str())),
                        Cell::Int(i) => Some(ByteArray::from(i.to_string().as_str())),
                        Cell::Float(f) => Some(ByteArray::from(format!("{f:?}").as_str())),
                        Cell::Bool(b) => Some(ByteArray::from(b.to_string().as_str())),
                    })
                    .collect();
                w.typed::<ByteArrayType>()
                    .write_batch(&v, Some(&levels), None)?;
            }
        }
        w.close()?;
    }
    group.close()?;
    writer.close()?;
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sweep::{Row, Status};
    use parquet::file::reader::{FileReader, SerializedFileReader};
    use parquet::record::Field;

    #[test]
    fn parquet_reads_back_as_the_table() {
        let rows: Vec<Row> = (0..3)
            .map(|i| Row {
                run: i,
                id: format!("id{i}"),
                values: vec![("current.north".into(), Cell::Float(0.1 * i as f64))],
                seed: 7,
                status: if i == 2 { Status::Diverged } else { Status::Ok },
                error: (i == 2).then(|| "boom".to_string()),
                metrics: if i == 2 {
                    vec![]
                } else {
                    vec![
                        ("steps".into(), Cell::Int(10 + i as i64)),
                        ("rms_m".into(), Cell::Float(0.5 / (i + 1) as f64)),
                        ("ok".into(), Cell::Bool(i == 0)),
                    ]
                },
            })
            .collect();
        let t = Table::new(&["current.north".into()], rows);
        let tmp = tempfile::tempdir().unwrap();
        let path = tmp.path().join("runs.parquet");
        std::fs::write(&path, table_parquet(&t).unwrap()).unwrap();
        let r = SerializedFileReader::new(std::fs::File::open(&path).unwrap()).unwrap();
        let names: Vec<String> = r
            .metadata()
            .file_metadata()
            .schema_descr()
            .columns()
            .iter()
            .map(|c| c.name().to_string())
            .collect();
        let want: Vec<String> = t.columns.iter().map(|c| c.name.clone()).collect();
        assert_eq!(names, want);
        let got: Vec<Vec<Field>> = r
            .get_row_iter(None)
            .unwrap()
            .map(|row| {
                row.unwrap()
                    .get_column_iter()
                    .map(|(_, f)| f.clone())
                    .collect()
            })
            .collect();
        assert_eq!(got.len(), 3);
        assert_eq!(got[1][0], Field::Long(1));
        assert_eq!(got[1][2], Field::Double(0.1));
        assert_eq!(got[1][3], Field::Long(7));
        assert_eq!(got[1][4], Field::Str("ok".into()));
        assert_eq!(got[1][6], Field::Long(11));
        assert_eq!(got[1][7], Field::Double(0.25));
        assert_eq!(got[0][8], Field::Bool(true));
        assert_eq!(got[2][5], Field::Str("boom".into()));
        assert_eq!(got[2][6], Field::Null);
        assert_eq!(got[0][5], Field::Null);
    }
}
