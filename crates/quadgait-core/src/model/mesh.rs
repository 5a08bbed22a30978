//! STL parts: loading with `stl_io`, unit conversion, and the convex hull the paper's simulator
//! used instead of the raw, non-convex shapes (section 3.1). Owns no physics; the hull is plain
//! geometry that `model::build` hands to rapier and the renderer draws from the same vertices.

use std::path::{Path, PathBuf};

use glam::Vec3;

/// Errors loading a part. One line each, naming the file.
#[derive(Debug, thiserror::Error)]
pub enum MeshError {
    /// The file could not be opened.
    #[error("cannot open STL {path}: {source}")]
    Open {
        /// The file.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// The file is not a readable STL.
    #[error("STL {path} is corrupt: {source}")]
    Corrupt {
        /// The file.
        path: PathBuf,
        /// The reader's message.
        source: std::io::Error,
    },
    /// The file is readable but unusable as a solid part.
    #[error("STL {path} is unusable: {why}")]
    Degenerate {
        /// The file.
        path: PathBuf,
        /// What is wrong.
        why: String,
    },
}

/// A triangle mesh in metres, in its part's own frame.
#[derive(Clone, Debug, PartialEq)]
pub struct TriMesh {
    /// Vertex positions.
    pub vertices: Vec<Vec3>,
    /// Triangles as indices into `vertices`.
    pub triangles: Vec<[u32; 3]>,
}

/// Below this, a mesh's volume relative to its convex hull means the hull would misrepresent the
/// part badly (the paper "morphed the imported shapes into stable convex shapes"; a part must be
/// close enough to convex for that to be honest). The shipped parts are ≥ 0.7.
pub const MIN_VOLUME_FRACTION_OF_HULL: f64 = 0.5;

/// Largest extent of a part, metres: a part of a small legged robot is well under this, and a
/// mesh in the wrong unit (metres read as millimetres the other way round) is caught here.
pub const MAX_PART_SIZE_M: f32 = 10.0;

/// Most points a convex hull is built from ([`TriMesh::hull_points`]).
pub const MAX_HULL_POINTS: usize = 1024;

/// Largest STL file read (a binary STL of about 1.3 M triangles), so that a wrong path such as a
/// device or a huge file is refused before it is read into memory.
pub const MAX_STL_BYTES: u64 = 64 * 1024 * 1024;

/// The bytes of the STL at `path`: a regular file of at most [`MAX_STL_BYTES`], read no further
/// ([`super::input::open_input`]). A binary STL must hold the triangles its header declares
/// (84 + 50·count bytes): a header claiming billions of triangles is refused here rather than
/// trusted by the parser's allocation.
pub(crate) fn read_stl_bytes(path: &Path) -> Result<Vec<u8>, MeshError> {
    use std::io::Read;
    let unusable = |why: String| MeshError::Degenerate {
        path: path.to_owned(),
        why,
    };
    let mut bytes = Vec::new();
    // The web build has no files: its shipped meshes come from the binary.
    #[cfg(target_arch = "wasm32")]
    if let Some(embedded) = super::assets::embedded(path) {
        return Ok(embedded.to_vec());
    }
    super::input::open_input(path, MAX_STL_BYTES)
        .and_then(|mut f| f.read_to_end(&mut bytes))
        .map_err(|source| match source.kind() {
            std::io::ErrorKind::InvalidInput => unusable(source.to_string()),
            _ => MeshError::Open {
                path: path.to_owned(),
                source,
            },
        })?;
    let ascii = bytes.starts_with(b"solid");
    if !ascii && bytes.len() >= 84 {
        let count = u32::from_le_bytes([bytes[80], bytes[81], bytes[82], bytes[83]]);
        let expected = 84 + 50 * u64::from(count);
        if expected > bytes.len() as u64 {
            return Err(unusable(format!(
                "its header declares {count} triangles ({expected} bytes) in {} bytes",
                bytes.len()
            )));
        }
    }
    Ok(bytes)
}

impl TriMesh {
    /// Reads an STL (ASCII or binary) whose coordinates are in millimetres.
    pub fn load_stl_mm(path: &Path) -> Result<Self, MeshError> {
        Self::from_stl_bytes_mm(path, read_stl_bytes(path)?)
    }

    /// Parses the STL bytes read from `path` (named in errors), coordinates in millimetres: a
    /// caller that also hashes the file reads it once.
    pub fn from_stl_bytes_mm(path: &Path, bytes: Vec<u8>) -> Result<Self, MeshError> {
        let indexed = stl_io::read_stl(&mut std::io::Cursor::new(bytes)).map_err(|source| {
            MeshError::Corrupt {
                path: path.to_owned(),
                source,
            }
        })?;
        let vertices: Vec<Vec3> = indexed
            .vertices
            .iter()
            .map(|v| Vec3::new(v[0], v[1], v[2]) * 1.0e-3)
            .collect();
        let triangles: Vec<[u32; 3]> = indexed
            .faces
            .iter()
            .map(|f| f.vertices.map(|i| i as u32))
            .collect();
        let mesh = TriMesh {
            vertices,
            triangles,
        };
        mesh.check(path)?;
        Ok(mesh)
    }

    fn check(&self, path: &Path) -> Result<(), MeshError> {
        let bad = |why: String| MeshError::Degenerate {
            path: path.to_owned(),
            why,
        };
        if self.triangles.len() < 4 {
            return Err(bad(format!(
                "{} triangles, a solid needs at least 4",
                self.triangles.len()
            )));
        }
        if self.vertices.iter().any(|v| !v.is_finite()) {
            return Err(bad("a vertex is NaN or infinite".into()));
        }
        let across_m = self.aabb_size().max_element();
        if across_m > MAX_PART_SIZE_M {
            return Err(bad(format!(
                "it is {across_m:.3e} m across, more than a part of a small robot can be \
                 ({MAX_PART_SIZE_M} m; STL units are millimetres)"
            )));
        }
        let hull_volume = self.hull_volume_m3().ok_or_else(|| {
            bad("its points are coplanar or collinear: no convex hull with volume".into())
        })?;
        let extent = self.aabb_size();
        if hull_volume < 1e-12 || extent.min_element() < 1e-5 {
            return Err(bad(format!(
                "it is flat (hull volume {:.3e} m^3, smallest extent {:.3} mm)",
                hull_volume,
                extent.min_element() * 1e3
            )));
        }
        let fraction = self.volume_m3().abs() / hull_volume;
        if fraction < MIN_VOLUME_FRACTION_OF_HULL {
            return Err(bad(format!(
                "it is far from convex: its volume is {:.0} % of its convex hull's (minimum {:.0} %)",
                fraction * 100.0,
                MIN_VOLUME_FRACTION_OF_HULL * 100.0
            )));
        }
        Ok(())
    }

    /// Signed volume enclosed by the triangles (divergence theorem); positive for outward winding.
    pub fn volume_m3(&self) -> f64 {
        self.triangles
            .iter()
            .map(|t| {
                let [a, b, c] = t.map(|i| self.vertices[i as usize].as_dvec3());
                a.dot(b.cross(c)) / 6.0
            })
            .sum()
    }

    /// The points the convex hull is built from: every vertex of a coarse mesh; for a fine one
    /// (more than [`MAX_HULL_POINTS`] vertices) the most extreme vertex along each of
    /// [`MAX_HULL_POINTS`] directions spread over the sphere. Quickhull on tens of thousands of
    /// nearly coplanar f32 points returns a degenerate hull (a valid 20 k-triangle sphere came out
    /// "flat"); the extreme points span the same hull to within the mesh's own facet size.
    pub fn hull_points(&self) -> Vec<Vec3> {
        if self.vertices.len() <= MAX_HULL_POINTS {
            return self.vertices.clone();
        }
        let golden = std::f32::consts::PI * (3.0 - 5.0f32.sqrt());
        let n = MAX_HULL_POINTS as f32;
        let mut chosen: Vec<usize> = (0..MAX_HULL_POINTS)
            .map(|i| {
                let z = 1.0 - 2.0 * (i as f32 + 0.5) / n;
                let r = (1.0 - z * z).sqrt();
                let a = golden * i as f32;
                let d = Vec3::new(r * a.cos(), r * a.sin(), z);
                let dots = self.vertices.iter().map(|v| v.dot(d));
                dots.enumerate()
                    .max_by(|x, y| x.1.total_cmp(&y.1))
                    .map_or(0, |(j, _)| j)
            })
            .collect();
        chosen.sort_unstable();
        chosen.dedup();
        chosen.into_iter().map(|j| self.vertices[j]).collect()
    }

    /// Volume of the convex hull, or `None` when the points span no volume.
    pub fn hull_volume_m3(&self) -> Option<f64> {
        let shape =
            rapier3d::parry::shape::ConvexPolyhedron::from_convex_hull(&self.hull_points())?;
        let mprops = rapier3d::parry::shape::Shape::mass_properties(&shape, 1.0);
        Some(f64::from(mprops.mass()))
    }

    /// Size of the axis-aligned bounding box.
    pub fn aabb_size(&self) -> Vec3 {
        let (lo, hi) = self.aabb();
        hi - lo
    }

    /// Axis-aligned bounding box (min, max).
    pub fn aabb(&self) -> (Vec3, Vec3) {
        self.vertices.iter().fold(
            (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY)),
            |(lo, hi), v| (lo.min(*v), hi.max(*v)),
        )
    }
}
