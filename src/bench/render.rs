//! A small software rasteriser: an orthographic z-buffered picture of a mesh with flat
//! Lambert shading, so a report reader can see clefts, holes and folds at a glance.
//!
//! Contract: [`render`] fits the mesh's bounding sphere into the image, seen from a fixed
//! direction (yaw 35°, pitch 25°). Faces whose front (by the mesh's dominant orientation,
//! from its signed volume) faces the viewer are blue-grey, faces showing their back are
//! orange — so a hole shows as an orange patch (the inside seen through it), and an
//! inconsistently oriented mesh as a patchwork. Background is white. An empty mesh gives a
//! white image.

use std::path::Path;

use nalgebra::{Rotation3, Vector3};

use crate::geometry::IndexedMesh;

/// An 8-bit RGB image, rows top to bottom.
#[derive(Clone, Debug, PartialEq)]
pub struct Image {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// `3 × width × height` bytes.
    pub rgb: Vec<u8>,
}

impl Image {
    /// The colour of pixel `(x, y)`.
    pub fn pixel(&self, x: u32, y: u32) -> [u8; 3] {
        let i = 3 * (y * self.width + x) as usize;
        [self.rgb[i], self.rgb[i + 1], self.rgb[i + 2]]
    }
}

/// The background colour.
pub const BACKGROUND: [u8; 3] = [255, 255, 255];
const FRONT: [f64; 3] = [150.0, 175.0, 215.0];
const BACK: [f64; 3] = [235.0, 140.0, 50.0];

/// Renders `mesh` into a `width × height` picture.
pub fn render(mesh: &IndexedMesh, width: u32, height: u32) -> Image {
    let (w, h) = (width as usize, height as usize);
    let mut rgb: Vec<u8> = BACKGROUND.iter().copied().cycle().take(3 * w * h).collect();
    let Some((lo, hi)) = mesh.bounding_box() else {
        return Image { width, height, rgb };
    };
    let centre = nalgebra::center(&lo, &hi);
    let radius = (hi - lo).norm() / 2.0;
    let scale = if radius > 0.0 {
        0.95 * (w.min(h) as f64) / 2.0 / radius
    } else {
        1.0
    };
    let rot = Rotation3::from_euler_angles(25f64.to_radians(), 0.0, 0.0)
        * Rotation3::from_euler_angles(0.0, 35f64.to_radians(), 0.0)
        * Rotation3::from_euler_angles(-90f64.to_radians(), 0.0, 0.0);
    let view: Vec<Vector3<f64>> = mesh
        .vertices
        .iter()
        .map(|p| {
            let q = rot * (p - centre);
            Vector3::new(
                w as f64 / 2.0 + scale * q.x,
                h as f64 / 2.0 - scale * q.y,
                scale * q.z,
            )
        })
        .collect();
    let outward = signed_volume(mesh) >= 0.0;
    let light = Vector3::new(-0.4, 0.5, 1.0).normalize();
    let mut depth = vec![f64::NEG_INFINITY; w * h];
    for f in &mesh.faces {
        let [a, b, c] = f.map(|i| view[i as usize]);
        // Normal in view space with screen y flipped back to "up".
        let flip = Vector3::new(1.0, -1.0, 1.0);
        let (pa, pb, pc) = (
            a.component_mul(&flip),
            b.component_mul(&flip),
            c.component_mul(&flip),
        );
        let n = (pb - pa).cross(&(pc - pa));
        let len = n.norm();
        if len == 0.0 || !len.is_finite() {
            continue;
        }
        let n = n / len;
        let front = (n.z > 0.0) == outward;
        let base = if front { FRONT } else { BACK };
        let shade = 0.3 + 0.7 * n.dot(&light).abs();
        let colour = base.map(|c| (c * shade).round().clamp(0.0, 255.0) as u8);
        fill(&mut rgb, &mut depth, w, h, [a, b, c], colour);
    }
    Image { width, height, rgb }
}

fn fill(
    rgb: &mut [u8],
    depth: &mut [f64],
    w: usize,
    h: usize,
    [a, b, c]: [Vector3<f64>; 3],
    colour: [u8; 3],
) {
    let area = edge(&a, &b, &c);
    if area == 0.0 {
        return;
    }
    let x0 = a.x.min(b.x).min(c.x).floor().max(0.0) as usize;
    let x1 = (a.x.max(b.x).max(c.x).ceil().min(w as f64 - 1.0)).max(0.0) as usize;
    let y0 = a.y.min(b.y).min(c.y).floor().max(0.0) as usize;
    let y1 = (a.y.max(b.y).max(c.y).ceil().min(h as f64 - 1.0)).max(0.0) as usize;
    for y in y0..=y1 {
        for x in x0..=x1 {
            let p = Vector3::new(x as f64 + 0.5, y as f64 + 0.5, 0.0);
            let (wa, wb, wc) = (edge(&b, &c, &p), edge(&c, &a, &p), edge(&a, &b, &p));
            let inside = if area > 0.0 {
                wa >= 0.0 && wb >= 0.0 && wc >= 0.0
            } else {
                wa <= 0.0 && wb <= 0.0 && wc <= 0.0
            };
            if !inside {
                continue;
            }
            let z = (wa * a.z + wb * b.z + wc * c.z) / area;
            let i = y * w + x;
            if z > depth[i] {
                depth[i] = z;
                rgb[3 * i..3 * i + 3].copy_from_slice(&colour);
            }
        }
    }
}

fn edge(a: &Vector3<f64>, b: &Vector3<f64>, p: &Vector3<f64>) -> f64 {
    (b.x - a.x) * (p.y - a.y) - (b.y - a.y) * (p.x - a.x)
}

fn signed_volume(mesh: &IndexedMesh) -> f64 {
    mesh.faces
        .iter()
        .map(|f| {
            let [a, b, c] = f.map(|i| mesh.vertices[i as usize].coords);
            a.dot(&b.cross(&c))
        })
        .sum()
}

/// Writes `image` as a PNG file, atomically.
pub fn write_png(path: &Path, image: &Image) -> std::io::Result<()> {
    crate::io::write_atomically(
        path,
        |out| {
            let mut encoder = png::Encoder::new(out, image.width, image.height);
            encoder.set_color(png::ColorType::Rgb);
            encoder.set_depth(png::BitDepth::Eight);
            let mut writer = encoder.write_header().map_err(std::io::Error::other)?;
            writer
                .write_image_data(&image.rgb)
                .map_err(std::io::Error::other)
        },
        |e| e,
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::data::cube_grid;

    #[test]
    fn a_cube_renders_three_shaded_front_faces() {
        let image = render(&cube_grid(2.0, 2), 64, 64);
        let mut colours = std::collections::HashSet::new();
        let mut covered = 0;
        for y in 0..64 {
            for x in 0..64 {
                let p = image.pixel(x, y);
                if p != BACKGROUND {
                    covered += 1;
                    colours.insert(p);
                    // Front faces only: blue dominates.
                    assert!(p[2] > p[0], "{p:?} at {x},{y}");
                }
            }
        }
        assert!(covered > 64 * 64 / 4, "{covered}");
        assert!(colours.len() >= 3, "{colours:?}");
        assert_eq!(image.pixel(0, 0), BACKGROUND);
    }

    #[test]
    fn a_hole_shows_the_inside() {
        let mut cube = cube_grid(2.0, 1);
        let full = render(&cube, 64, 64);
        cube.faces.truncate(6);
        let open = render(&cube, 64, 64);
        let orange = |im: &Image| im.rgb.chunks(3).filter(|p| p[0] > p[2]).count();
        assert_eq!(orange(&full), 0);
        assert!(orange(&open) > 0);
    }

    #[test]
    fn png_round_trip() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("c.png");
        let image = render(&cube_grid(1.0, 1), 32, 16);
        write_png(&path, &image).unwrap();
        let decoder = png::Decoder::new(std::fs::File::open(&path).unwrap());
        let reader = decoder.read_info().unwrap();
        assert_eq!((reader.info().width, reader.info().height), (32, 16));
    }

    #[test]
    fn an_empty_mesh_is_white() {
        let image = render(&IndexedMesh::default(), 8, 8);
        assert!(image.rgb.iter().all(|&b| b == 255));
    }
}
