//! VTK output: `.vti` files read back with a small independent reader, `.pvd` series,
//! rejected input and atomic writes.

use solidfluid::Error;
use solidfluid::output::{
    Field, ImageGrid, PvdSeries, write_pvti, write_vti, write_vti_fields, write_vti_piece,
};
use std::path::{Path, PathBuf};

/// A fresh directory for one test.
fn temp_dir(test: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("solidfluid-vtk-{}-{test}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("create the test directory");
    dir
}

/// The names of the files in `dir`, sorted.
fn listing(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .expect("read the test directory")
        .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

/// The value of attribute `name` in the element text `elem`.
fn attr<'a>(elem: &'a str, name: &str) -> Option<&'a str> {
    let key = format!(" {name}=\"");
    let start = elem.find(&key)? + key.len();
    let len = elem[start..].find('"')?;
    Some(&elem[start..start + len])
}

/// One `<DataArray>` read back: its attributes and values.
#[derive(Debug)]
struct Array {
    name: String,
    components: usize,
    offset: u64,
    in_field_data: bool,
    values: Vec<f64>,
}

/// A parsed `.vti` file: the XML head (everything before the `_`) and its arrays.
struct Vti {
    head: String,
    arrays: Vec<Array>,
}

impl Vti {
    fn array(&self, name: &str) -> &Array {
        let found: Vec<&Array> = self.arrays.iter().filter(|a| a.name == name).collect();
        assert_eq!(found.len(), 1, "exactly one array {name}");
        found[0]
    }

    fn element(&self, tag: &str) -> &str {
        let start = self.head.find(&format!("<{tag} ")).expect(tag);
        let len = self.head[start..].find('>').expect("element end");
        &self.head[start..=start + len]
    }
}

/// Reads a `.vti` in appended raw format with UInt64 headers, checking the layout:
/// offsets consecutive from 0, byte counts multiples of 8, the closing tags after the
/// last array.
fn read_vti(path: &Path) -> Vti {
    let bytes = std::fs::read(path).expect("read the .vti");
    let marker = b"<AppendedData encoding=\"raw\">";
    let at = bytes
        .windows(marker.len())
        .position(|w| w == marker)
        .expect("AppendedData");
    let underscore = at
        + marker.len()
        + bytes[at + marker.len()..]
            .iter()
            .position(|&b| b == b'_')
            .expect("_");
    let data = &bytes[underscore + 1..];
    let head = String::from_utf8(bytes[..underscore].to_vec()).expect("UTF-8 head");
    assert!(head.starts_with("<?xml version=\"1.0\"?>"));
    let vtkfile = &head[head.find("<VTKFile").expect("VTKFile")..];
    let vtkfile = &vtkfile[..vtkfile.find('>').expect(">")];
    assert_eq!(attr(vtkfile, "type"), Some("ImageData"));
    assert_eq!(attr(vtkfile, "byte_order"), Some("LittleEndian"));
    assert_eq!(attr(vtkfile, "header_type"), Some("UInt64"));

    let field_data = head
        .find("<FieldData>")
        .map(|s| (s, head.find("</FieldData>").expect("</FieldData>")));
    let mut arrays = Vec::new();
    let mut next_offset = 0u64;
    let mut pos = 0;
    while let Some(found) = head[pos..].find("<DataArray") {
        let start = pos + found;
        let end = start + head[start..].find("/>").expect("DataArray end");
        let elem = &head[start..end];
        pos = end;
        assert_eq!(attr(elem, "type"), Some("Float64"));
        assert_eq!(attr(elem, "format"), Some("appended"));
        let offset: u64 = attr(elem, "offset")
            .expect("offset")
            .parse()
            .expect("offset number");
        assert_eq!(offset, next_offset, "offsets are consecutive");
        let o = offset as usize;
        let count = u64::from_le_bytes(data[o..o + 8].try_into().expect("8 bytes"));
        assert_eq!(count % 8, 0);
        let values = data[o + 8..o + 8 + count as usize]
            .chunks_exact(8)
            .map(|c| f64::from_le_bytes(c.try_into().expect("8 bytes")))
            .collect();
        next_offset = offset + 8 + count;
        arrays.push(Array {
            name: attr(elem, "Name").expect("Name").to_owned(),
            components: attr(elem, "NumberOfComponents")
                .expect("components")
                .parse()
                .expect("number"),
            offset,
            in_field_data: field_data.is_some_and(|(a, b)| a < start && start < b),
            values,
        });
    }
    let tail = std::str::from_utf8(&data[next_offset as usize..]).expect("UTF-8 tail");
    assert_eq!(tail.trim(), "</AppendedData>\n</VTKFile>");
    Vti { head, arrays }
}

fn bits(values: &[f64]) -> Vec<u64> {
    values.iter().map(|v| v.to_bits()).collect()
}

fn parameter(err: Error) -> String {
    match err {
        Error::InvalidParameter { parameter, .. } => parameter,
        other => panic!("expected InvalidParameter, got {other:?}"),
    }
}

#[test]
fn scalar_fields_round_trip_exactly() {
    let dir = temp_dir("round-trip");
    let path = dir.join("fields.vti");
    let grid = ImageGrid::new([-1.0, 2.0], [0.5, 0.25], [3, 2]).expect("grid");
    let a: Vec<f64> = (0..2)
        .flat_map(|j| (0..3).map(move |i| (i + 10 * j) as f64))
        .collect();
    let b = [0.1, -0.0, f64::NAN, f64::INFINITY, 1e-300, -2.5e7];
    let time = 1.5e-6;
    write_vti(
        &path,
        &grid,
        Some(time),
        &[("a", &a[..]), ("b.p-2_x", &b[..])],
    )
    .expect("write");

    let vti = read_vti(&path);
    assert_eq!(
        attr(vti.element("ImageData"), "WholeExtent"),
        Some("0 3 0 2 0 0")
    );
    assert_eq!(attr(vti.element("Piece"), "Extent"), Some("0 3 0 2 0 0"));
    assert_eq!(attr(vti.element("ImageData"), "Origin"), Some("-1.0 2.0 0"));
    let spacing: Vec<f64> = attr(vti.element("ImageData"), "Spacing")
        .expect("Spacing")
        .split(' ')
        .map(|s| s.parse().expect("number"))
        .collect();
    assert_eq!(spacing[..2], [0.5, 0.25]);
    assert!(spacing[2] > 0.0);
    assert_eq!(attr(vti.element("CellData"), "Scalars"), Some("a"));

    assert_eq!(vti.arrays.len(), 3);
    let t = vti.array("TIME");
    assert!(t.in_field_data);
    assert_eq!((t.offset, t.components), (0, 1));
    assert_eq!(bits(&t.values), bits(&[time]));
    let ra = vti.array("a");
    assert!(!ra.in_field_data);
    assert_eq!(ra.components, 1);
    assert_eq!(
        ra.values,
        [0.0, 1.0, 2.0, 10.0, 11.0, 12.0],
        "index i + nx j"
    );
    assert_eq!(
        bits(&vti.array("b.p-2_x").values),
        bits(&b),
        "NaN, -0 and inf kept"
    );
    assert_eq!(grid.cell_centre(2, 1), [-1.0 + 2.5 * 0.5, 2.0 + 1.5 * 0.25]);
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn vectors_get_a_zero_z_component_and_time_is_optional() {
    let dir = temp_dir("vector");
    let path = dir.join("v.vti");
    let grid = ImageGrid::new([0.0, 0.0], [1e-3, 2e-3], [2, 2]).expect("grid");
    let u = [[1.0, -1.0], [2.0, -2.0], [3.0, -3.0], [4.0, -4.0]];
    let p = [1e5, 2e5, 3e5, 4e5];
    write_vti_fields(
        &path,
        &grid,
        None,
        &[("u", Field::Vector(&u)), ("p", Field::Scalar(&p))],
    )
    .expect("write");
    let vti = read_vti(&path);
    assert!(!vti.head.contains("FieldData"), "no TIME without a time");
    let cell_data = vti.element("CellData");
    assert_eq!(attr(cell_data, "Vectors"), Some("u"));
    assert_eq!(attr(cell_data, "Scalars"), Some("p"));
    let ru = vti.array("u");
    assert_eq!((ru.offset, ru.components), (0, 3));
    let expected: Vec<f64> = u.iter().flat_map(|&[x, y]| [x, y, 0.0]).collect();
    assert_eq!(ru.values, expected);
    assert_eq!(vti.array("p").values, p);
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn pvd_lists_the_snapshots_in_order_with_relative_paths() {
    let dir = temp_dir("pvd");
    std::fs::create_dir_all(dir.join("sub")).expect("sub");
    let grid = ImageGrid::new([0.0, 0.0], [1.0, 1.0], [1, 1]).expect("grid");
    let mut series = PvdSeries::new(dir.join("run.pvd"));
    assert!(series.is_empty());
    let times = [0.0, 1.25e-6, 2.5e-6];
    let files = [
        dir.join("s_0000.vti"),
        dir.join("sub").join("s_0001.vti"),
        std::env::temp_dir().join("elsewhere.vti"),
    ];
    for (k, (&t, file)) in times.iter().zip(&files).enumerate() {
        if k < 2 {
            write_vti(file, &grid, Some(t), &[("rho", &[1.0][..])]).expect("write");
        }
        series.push(t, file).expect("push");
        series.write().expect("write pvd");
        let text = std::fs::read_to_string(series.path()).expect("read pvd");
        assert_eq!(
            text.matches("<DataSet ").count(),
            k + 1,
            "valid after each snapshot"
        );
    }
    assert_eq!(series.len(), 3);

    let text = std::fs::read_to_string(dir.join("run.pvd")).expect("read pvd");
    assert!(text.starts_with("<?xml version=\"1.0\"?>"));
    assert!(text.contains("<VTKFile type=\"Collection\""));
    let open = text.find("<Collection>").expect("<Collection>");
    let close = text.find("</Collection>").expect("</Collection>");
    assert!(text.trim_end().ends_with("</VTKFile>"));
    let entries: Vec<&str> = text.split("<DataSet ").skip(1).collect();
    assert_eq!(entries.len(), 3);
    assert!(
        text.match_indices("<DataSet ")
            .all(|(at, _)| open < at && at < close)
    );
    let steps: Vec<f64> = entries
        .iter()
        .map(|e| {
            attr(&format!(" {e}"), "timestep")
                .expect("timestep")
                .parse()
                .expect("time")
        })
        .collect();
    assert_eq!(steps, times, "in push order, round-tripped");
    let file = |k: usize| {
        attr(&format!(" {}", entries[k]), "file")
            .expect("file")
            .to_owned()
    };
    assert_eq!(file(0), "s_0000.vti");
    assert_eq!(file(1), "sub/s_0001.vti");
    assert!(
        Path::new(&file(2)).is_absolute(),
        "outside the .pvd's directory: absolute"
    );
    assert!(!listing(&dir).iter().any(|n| n.ends_with(".tmp")));
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn bad_input_is_rejected_naming_the_parameter() {
    let dir = temp_dir("errors");
    let path = dir.join("bad.vti");
    let grid = ImageGrid::new([0.0, 0.0], [1.0, 1.0], [3, 2]).expect("grid");
    let six = [0.0; 6];
    let five = [0.0; 5];
    type Fields<'a> = Vec<(&'a str, &'a [f64])>;
    let cases: Vec<(&str, Fields)> = vec![
        ("fields[\"rho\"]", vec![("rho", &five[..])]),
        ("field name", vec![("rho", &six[..]), ("rho", &six[..])]),
        ("field name", vec![("rho p", &six[..])]),
        ("field name", vec![("a\"b", &six[..])]),
        ("field name", vec![("", &six[..])]),
        ("field name", vec![("ρ", &six[..])]),
    ];
    for (expected, fields) in cases {
        let err = write_vti(&path, &grid, Some(0.0), &fields).expect_err("rejected");
        assert_eq!(parameter(err), expected);
    }
    let err = write_vti(&path, &grid, Some(f64::NAN), &[("rho", &six[..])]).expect_err("NaN time");
    assert_eq!(parameter(err), "time");

    assert_eq!(
        parameter(ImageGrid::new([0.0, 0.0], [1.0, 1.0], [0, 2]).expect_err("zero")),
        "cells"
    );
    assert_eq!(
        parameter(ImageGrid::new([0.0, 0.0], [1.0, 1.0], [3, 0]).expect_err("zero")),
        "cells"
    );
    assert_eq!(
        parameter(ImageGrid::new([0.0, 0.0], [-1.0, 1.0], [3, 2]).expect_err("neg")),
        "spacing"
    );
    assert_eq!(
        parameter(ImageGrid::new([0.0, 0.0], [1.0, 0.0], [3, 2]).expect_err("zero")),
        "spacing"
    );
    assert_eq!(
        parameter(ImageGrid::new([0.0, 0.0], [1.0, f64::INFINITY], [3, 2]).expect_err("inf")),
        "spacing"
    );
    assert_eq!(
        parameter(ImageGrid::new([f64::NAN, 0.0], [1.0, 1.0], [3, 2]).expect_err("nan")),
        "origin"
    );
    // The public fields bypass `new`; `write_vti` validates again.
    let zero = ImageGrid {
        cells: [0, 0],
        ..grid
    };
    assert_eq!(
        parameter(write_vti(&path, &zero, None, &[]).expect_err("zero cells")),
        "cells"
    );

    let mut series = PvdSeries::new(dir.join("run.pvd"));
    assert_eq!(
        parameter(series.push(f64::INFINITY, &path).expect_err("inf")),
        "time"
    );
    assert!(series.is_empty());
    assert!(
        listing(&dir).is_empty(),
        "nothing written on rejected input"
    );

    // A missing directory is an I/O error, not a panic, and leaves nothing behind.
    let missing = dir.join("no-such-dir").join("x.vti");
    assert!(matches!(
        write_vti(&missing, &grid, None, &[("rho", &six[..])]),
        Err(Error::Io(_))
    ));
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn writes_are_atomic_and_leave_no_temporary_file() {
    let dir = temp_dir("atomic");
    let path = dir.join("f.vti");
    let grid = ImageGrid::new([0.0, 0.0], [1.0, 1.0], [2, 1]).expect("grid");
    write_vti(&path, &grid, Some(0.0), &[("rho", &[1.0, 2.0][..])]).expect("first");
    assert_eq!(listing(&dir), ["f.vti"]);
    // Overwriting replaces the file in one piece.
    write_vti(&path, &grid, Some(1.0), &[("rho", &[3.0, 4.0][..])]).expect("second");
    assert_eq!(listing(&dir), ["f.vti"]);
    assert_eq!(read_vti(&path).array("rho").values, [3.0, 4.0]);
    // A stale temporary file from an interrupted run is replaced and consumed.
    std::fs::write(dir.join("f.vti.tmp"), b"stale").expect("stale tmp");
    write_vti(&path, &grid, None, &[("rho", &[5.0, 6.0][..])]).expect("third");
    assert_eq!(listing(&dir), ["f.vti"]);
    let mut series = PvdSeries::new(dir.join("run.pvd"));
    series.push(0.0, &path).expect("push");
    series.write().expect("pvd");
    series.write().expect("pvd again");
    assert_eq!(listing(&dir), ["f.vti", "run.pvd"]);
    std::fs::remove_dir_all(&dir).ok();
}

/// Pieces of a distributed run: each holds its rows' values with its extent in the whole
/// grid, and together they are the whole image's arrays; the `.pvti` lists them with
/// relative paths.
#[test]
fn pieces_and_their_parallel_index_make_the_whole_image() {
    let dir = temp_dir("pieces");
    let grid = ImageGrid::new([0.0, -1.0], [0.1, 0.2], [4, 5]).expect("grid");
    let rho: Vec<f64> = (0..20).map(|c| c as f64 * 1.5).collect();
    let vel: Vec<[f64; 2]> = (0..20).map(|c| [c as f64, -(c as f64)]).collect();
    let whole = dir.join("whole.vti");
    let fields = |r: std::ops::Range<usize>| {
        let cells = 4 * r.start..4 * r.end;
        (rho[cells.clone()].to_vec(), vel[cells].to_vec())
    };
    write_vti_fields(
        &whole,
        &grid,
        Some(2e-6),
        &[
            ("rho", Field::Scalar(&rho)),
            ("velocity", Field::Vector(&vel)),
        ],
    )
    .expect("whole");
    let whole = read_vti(&whole);
    let pieces = [(0..2, dir.join("p0.vti")), (2..5, dir.join("p1.vti"))];
    let mut joined: Vec<f64> = Vec::new();
    let mut joined_vel: Vec<f64> = Vec::new();
    for (rows, path) in &pieces {
        let (r, v) = fields(rows.clone());
        let f = [("rho", Field::Scalar(&r)), ("velocity", Field::Vector(&v))];
        write_vti_piece(path, &grid, rows.clone(), Some(2e-6), &f).expect("piece");
        let piece = read_vti(path);
        assert_eq!(
            attr(piece.element("ImageData"), "WholeExtent"),
            Some("0 4 0 5 0 0")
        );
        let extent = format!("0 4 {} {} 0 0", rows.start, rows.end);
        assert_eq!(
            attr(piece.element("Piece"), "Extent"),
            Some(extent.as_str())
        );
        assert_eq!(
            attr(piece.element("ImageData"), "Origin"),
            Some("0.0 -1.0 0")
        );
        joined.extend(&piece.array("rho").values);
        joined_vel.extend(&piece.array("velocity").values);
    }
    assert_eq!(bits(&joined), bits(&whole.array("rho").values));
    assert_eq!(bits(&joined_vel), bits(&whole.array("velocity").values));

    let (r, v) = fields(0..2);
    let f = [("rho", Field::Scalar(&r)), ("velocity", Field::Vector(&v))];
    let index = dir.join("fields.pvti");
    write_pvti(&index, &grid, &pieces, &f).expect("index");
    let text = std::fs::read_to_string(&index).expect("read the index");
    assert!(text.contains("<VTKFile type=\"PImageData\""), "{text}");
    assert!(text.contains("WholeExtent=\"0 4 0 5 0 0\""), "{text}");
    assert!(text.contains("<PDataArray type=\"Float64\" Name=\"rho\" NumberOfComponents=\"1\"/>"));
    assert!(text.contains("Name=\"velocity\" NumberOfComponents=\"3\""));
    assert!(
        text.contains("<Piece Extent=\"0 4 0 2 0 0\" Source=\"p0.vti\"/>"),
        "{text}"
    );
    assert!(
        text.contains("<Piece Extent=\"0 4 2 5 0 0\" Source=\"p1.vti\"/>"),
        "{text}"
    );

    // Rows outside the grid, wrong lengths and an empty index are rejected.
    let bad = dir.join("bad.vti");
    assert_eq!(
        parameter(write_vti_piece(&bad, &grid, 4..6, None, &f).unwrap_err()),
        "rows"
    );
    assert_eq!(
        parameter(write_vti_piece(&bad, &grid, 3..3, None, &f).unwrap_err()),
        "rows"
    );
    assert_eq!(
        parameter(write_vti_piece(&bad, &grid, 0..3, None, &f).unwrap_err()),
        "fields[\"rho\"]"
    );
    assert_eq!(
        parameter(write_pvti(&index, &grid, &[], &f).unwrap_err()),
        "pieces"
    );
    assert!(!bad.exists());
    std::fs::remove_dir_all(&dir).ok();
}
