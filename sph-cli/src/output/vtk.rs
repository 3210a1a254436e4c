//! VTK XML PolyData frames and the ParaView `.pvd` time series.

use nalgebra::SVector;
use sph::core::Snapshot;
use std::fmt::Write;

/// Appends `values` separated by spaces, lines of at most 8 values.
fn push_values(out: &mut String, values: impl Iterator<Item = String>) {
    for (k, v) in values.enumerate() {
        out.push(if k % 8 == 0 { '\n' } else { ' ' });
        out.push_str(&v);
    }
    out.push('\n');
}

/// The components of a D-vector padded to 3 (VTK points are 3D).
fn xyz<const D: usize>(v: &SVector<f64, D>) -> [f64; 3] {
    std::array::from_fn(|k| if k < D { v[k] } else { 0.0 })
}

/// A frame as VTK XML PolyData (ASCII): points with one vertex cell each, and
/// point arrays `id`, `velocity` (3 components), `density`, `pressure`.
pub fn vtp<const D: usize>(s: &Snapshot<D>) -> String {
    let n = s.len();
    let mut out = String::with_capacity(n * 120 + 1024);
    out.push_str("<?xml version=\"1.0\"?>\n");
    out.push_str("<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n<PolyData>\n");
    let _ = writeln!(
        out,
        "<Piece NumberOfPoints=\"{n}\" NumberOfVerts=\"{n}\" NumberOfLines=\"0\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">"
    );
    out.push_str("<PointData Scalars=\"density\" Vectors=\"velocity\">\n");
    out.push_str("<DataArray type=\"UInt32\" Name=\"id\" format=\"ascii\">");
    push_values(&mut out, s.ids.iter().map(u32::to_string));
    out.push_str("</DataArray>\n<DataArray type=\"Float64\" Name=\"velocity\" NumberOfComponents=\"3\" format=\"ascii\">");
    push_values(
        &mut out,
        s.velocities.iter().flat_map(xyz).map(|c| format!("{c:e}")),
    );
    out.push_str("</DataArray>\n<DataArray type=\"Float64\" Name=\"density\" format=\"ascii\">");
    push_values(&mut out, s.densities.iter().map(|c| format!("{c:e}")));
    out.push_str("</DataArray>\n<DataArray type=\"Float64\" Name=\"pressure\" format=\"ascii\">");
    push_values(&mut out, s.pressures.iter().map(|c| format!("{c:e}")));
    out.push_str("</DataArray>\n</PointData>\n<Points>\n<DataArray type=\"Float64\" Name=\"Points\" NumberOfComponents=\"3\" format=\"ascii\">");
    push_values(
        &mut out,
        s.positions.iter().flat_map(xyz).map(|c| format!("{c:e}")),
    );
    out.push_str("</DataArray>\n</Points>\n<Verts>\n<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">");
    push_values(&mut out, (0..n).map(|k| k.to_string()));
    out.push_str("</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">");
    push_values(&mut out, (1..=n).map(|k| k.to_string()));
    out.push_str("</DataArray>\n</Verts>\n</Piece>\n</PolyData>\n</VTKFile>\n");
    out
}

/// A ParaView collection listing `(time, relative file)` frames in order.
pub fn pvd(frames: &[(f64, String)]) -> String {
    let mut out = String::from(
        "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n<Collection>\n",
    );
    for (t, file) in frames {
        let _ = writeln!(
            out,
            "<DataSet timestep=\"{t:e}\" group=\"\" part=\"0\" file=\"{file}\"/>"
        );
    }
    out.push_str("</Collection>\n</VTKFile>\n");
    out
}
