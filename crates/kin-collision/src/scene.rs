//! Scenes: the obstacles around a robot, built in code or read from a scene file.
//!
//! Every obstacle is a solid in the world frame (the chain's world frame, metres):
//!
//! | kind (file key) | type | fields |
//! | --- | --- | --- |
//! | `sphere` | [`Sphere`] | `center`, `radius` |
//! | `box` | [`Cuboid`] | `center`, `half_extents`, `rotation` (quaternion `[x, y, z, w]`, optional, default identity; normalised) |
//! | `capsule` | [`Capsule`] | `a`, `b` (the axis' ends), `radius`: every point within `radius` of the segment |
//! | `cylinder` | [`Cylinder`] | `a`, `b` (the centres of its flat end discs), `radius` |
//! | `plane` | [`HalfSpace`] | `normal`, `offset`: the solid is `{x : normal · x <= offset}`; the free side is the one `normal` points to |
//! | `points` | [`PointCloud`] | `points = [[x, y, z], ...]` or `file = "cloud.csv"`, and `radius` (every point is a ball of that radius) |
//!
//! # The scene file
//! TOML (or the same structure in JSON: an object whose keys are the kinds, each a list of objects).
//! Vectors are lists of three numbers. A CSV point file has one point `x,y,z` a line; blank lines,
//! lines starting with `#` and a first line that is not numeric (a header) are skipped. Its path is
//! relative to the scene file's folder (or, for a scene read from a string, to the current folder).
//!
//! ```toml
//! [[sphere]]
//! center = [0.5, 0.0, 0.3]
//! radius = 0.1
//!
//! [[box]]
//! center = [0.6, 0.0, -0.05]
//! half_extents = [0.4, 0.6, 0.05]
//! rotation = [0.0, 0.0, 0.0, 1.0]
//!
//! [[plane]]
//! normal = [0.0, 0.0, 1.0]
//! offset = -0.1
//!
//! [[points]]
//! points = [[0.4, 0.4, 0.2], [0.4, 0.42, 0.2]]
//! radius = 0.005
//! ```
//!
//! Unknown kinds and fields, missing fields, wrong types, negative or NaN radii and extents, zero
//! quaternions and normals, and non-finite coordinates are refused with a [`SceneError`] naming the
//! entry (kind and index) and the field.

use std::path::{Path, PathBuf};

use nalgebra::{Point3, Quaternion, Unit, UnitQuaternion, Vector3};
use serde_json::{Map, Value, json};

use crate::points::PointCloud;
use crate::{SceneError, Sphere};

/// An oriented box: `center`, `half_extents` along its own axes, and the `rotation` from its axes to
/// the world's.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cuboid {
    /// The centre, world frame.
    pub center: Point3<f64>,
    /// Half the side lengths along the box's x, y, z axes; non-negative.
    pub half_extents: Vector3<f64>,
    /// The box's orientation: its axes in the world are the columns of this rotation.
    pub rotation: UnitQuaternion<f64>,
}

/// Every point within `radius` of the segment from `a` to `b`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Capsule {
    /// One end of the axis.
    pub a: Point3<f64>,
    /// The other end of the axis (may equal `a`: a ball).
    pub b: Point3<f64>,
    /// The radius; non-negative.
    pub radius: f64,
}

/// A solid circular cylinder with flat ends: the discs of `radius` centred at `a` and `b`, normal to
/// the axis `b - a`, and everything between them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cylinder {
    /// The centre of one end disc.
    pub a: Point3<f64>,
    /// The centre of the other end disc; differs from `a`.
    pub b: Point3<f64>,
    /// The radius; non-negative.
    pub radius: f64,
}

/// The solid half-space `{x : normal · x <= offset}`, `normal` of unit length; the free side is the
/// one `normal` points to. A floor at height `h`: normal `(0, 0, 1)`, offset `h`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HalfSpace {
    /// The outward unit normal (pointing into free space).
    pub normal: Unit<Vector3<f64>>,
    /// The boundary plane's signed distance from the origin along `normal`, metres.
    pub offset: f64,
}

/// One obstacle of a scene, by kind and index among obstacles of that kind.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Obstacle {
    /// [`Scene::spheres`]`[i]`.
    Sphere(usize),
    /// [`Scene::boxes`]`[i]`.
    Box(usize),
    /// [`Scene::capsules`]`[i]`.
    Capsule(usize),
    /// [`Scene::cylinders`]`[i]`.
    Cylinder(usize),
    /// [`Scene::planes`]`[i]`.
    Plane(usize),
    /// Point `point` of [`Scene::point_clouds`]`[cloud]`.
    Point {
        /// The cloud's index.
        cloud: usize,
        /// The point's index in the cloud.
        point: usize,
    },
}

impl core::fmt::Display for Obstacle {
    /// `sphere 0`, `box 2`, ..., `points 1 (point 17)`: the kind as in the scene file and the index.
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            Obstacle::Sphere(i) => write!(f, "sphere {i}"),
            Obstacle::Box(i) => write!(f, "box {i}"),
            Obstacle::Capsule(i) => write!(f, "capsule {i}"),
            Obstacle::Cylinder(i) => write!(f, "cylinder {i}"),
            Obstacle::Plane(i) => write!(f, "plane {i}"),
            Obstacle::Point { cloud, point } => write!(f, "points {cloud} (point {point})"),
        }
    }
}

/// The obstacles around a robot, in the world frame. See the [module documentation](self) for the
/// kinds and the scene file.
///
/// ```
/// use kin_collision::Scene;
/// use nalgebra::{Point3, Vector3};
///
/// let mut scene = Scene::new();
/// scene.add_sphere(Point3::new(0.5, 0.0, 0.3), 0.1)?;
/// scene.add_box(Point3::new(0.6, 0.0, -0.05), Vector3::new(0.4, 0.6, 0.05), None)?;
/// scene.add_plane(Vector3::new(0.0, 0.0, 1.0), -0.1)?;
/// assert!(scene.add_sphere(Point3::origin(), -1.0).is_err());
/// let again = Scene::from_toml_str(&scene.to_toml())?;
/// assert_eq!(again, scene);
/// assert_eq!(again.len(), 3);
/// # Ok::<(), kin_collision::SceneError>(())
/// ```
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Scene {
    spheres: Vec<Sphere>,
    boxes: Vec<Cuboid>,
    capsules: Vec<Capsule>,
    cylinders: Vec<Cylinder>,
    planes: Vec<HalfSpace>,
    clouds: Vec<PointCloud>,
}

fn bad(kind: &'static str, index: usize, field: &'static str, problem: &'static str) -> SceneError {
    SceneError::InvalidValue { kind, index, field, problem }
}

fn finite_point(kind: &'static str, index: usize, field: &'static str, p: &Point3<f64>) -> Result<(), SceneError> {
    if p.iter().all(|v| v.is_finite()) { Ok(()) } else { Err(bad(kind, index, field, "is not finite")) }
}

fn radius_ok(kind: &'static str, index: usize, field: &'static str, r: f64) -> Result<(), SceneError> {
    if r.is_nan() {
        Err(bad(kind, index, field, "is NaN"))
    } else if r < 0.0 {
        Err(bad(kind, index, field, "is negative"))
    } else if !r.is_finite() {
        Err(bad(kind, index, field, "is infinite"))
    } else {
        Ok(())
    }
}

impl Scene {
    /// An empty scene.
    pub fn new() -> Self {
        Scene::default()
    }

    /// Adds a ball (world-frame centre, radius in metres).
    ///
    /// # Errors
    /// [`SceneError::InvalidValue`] for a non-finite centre or a negative, NaN or infinite radius.
    pub fn add_sphere(&mut self, center: Point3<f64>, radius: f64) -> Result<(), SceneError> {
        let i = self.spheres.len();
        finite_point("sphere", i, "center", &center)?;
        radius_ok("sphere", i, "radius", radius)?;
        self.spheres.push(Sphere { center, radius });
        Ok(())
    }

    /// Adds an oriented box; `rotation` is a quaternion `[x, y, z, w]` (normalised here; `None`: the
    /// identity).
    ///
    /// # Errors
    /// [`SceneError::InvalidValue`] for a non-finite centre, a negative, NaN or infinite half extent, or
    /// a zero or non-finite quaternion.
    pub fn add_box(
        &mut self,
        center: Point3<f64>,
        half_extents: Vector3<f64>,
        rotation: Option<[f64; 4]>,
    ) -> Result<(), SceneError> {
        let i = self.boxes.len();
        finite_point("box", i, "center", &center)?;
        for &h in half_extents.iter() {
            radius_ok("box", i, "half_extents", h)?;
        }
        let rotation = match rotation {
            None => UnitQuaternion::identity(),
            Some([x, y, z, w]) => {
                let q = Quaternion::new(w, x, y, z);
                if !q.coords.iter().all(|v| v.is_finite()) {
                    return Err(bad("box", i, "rotation", "is not finite"));
                }
                // Already of unit length (as written by `to_toml`): kept as is, so that files round-trip.
                if (q.norm_squared() - 1.0).abs() <= 4.0 * f64::EPSILON {
                    UnitQuaternion::new_unchecked(q)
                } else {
                    UnitQuaternion::try_new(q, 1e-12).ok_or(bad("box", i, "rotation", "is a zero quaternion"))?
                }
            }
        };
        self.boxes.push(Cuboid { center, half_extents, rotation });
        Ok(())
    }

    /// Adds a capsule: every point within `radius` of the segment `a`–`b`.
    ///
    /// # Errors
    /// [`SceneError::InvalidValue`] for a non-finite end or a negative, NaN or infinite radius.
    pub fn add_capsule(&mut self, a: Point3<f64>, b: Point3<f64>, radius: f64) -> Result<(), SceneError> {
        let i = self.capsules.len();
        finite_point("capsule", i, "a", &a)?;
        finite_point("capsule", i, "b", &b)?;
        radius_ok("capsule", i, "radius", radius)?;
        self.capsules.push(Capsule { a, b, radius });
        Ok(())
    }

    /// Adds a solid cylinder whose flat end discs are centred at `a` and `b`.
    ///
    /// # Errors
    /// [`SceneError::InvalidValue`] for a non-finite end, ends that coincide, or a negative, NaN or
    /// infinite radius.
    pub fn add_cylinder(&mut self, a: Point3<f64>, b: Point3<f64>, radius: f64) -> Result<(), SceneError> {
        let i = self.cylinders.len();
        finite_point("cylinder", i, "a", &a)?;
        finite_point("cylinder", i, "b", &b)?;
        radius_ok("cylinder", i, "radius", radius)?;
        if (b - a).norm() <= 1e-12 {
            return Err(bad("cylinder", i, "b", "coincides with `a`"));
        }
        self.cylinders.push(Cylinder { a, b, radius });
        Ok(())
    }

    /// Adds the solid half-space `{x : normal · x <= offset}` (the free side is the one `normal`
    /// points to). `normal` need not be of unit length: it and `offset` are divided by its length.
    ///
    /// # Errors
    /// [`SceneError::InvalidValue`] for a zero or non-finite normal or a non-finite offset.
    pub fn add_plane(&mut self, normal: Vector3<f64>, offset: f64) -> Result<(), SceneError> {
        let i = self.planes.len();
        if !normal.iter().all(|v| v.is_finite()) {
            return Err(bad("plane", i, "normal", "is not finite"));
        }
        if !offset.is_finite() {
            return Err(bad("plane", i, "offset", "is not finite"));
        }
        let len = normal.norm();
        if len <= 1e-12 {
            return Err(bad("plane", i, "normal", "is zero"));
        }
        // Already of unit length (as written by `to_toml`): kept as is, so that files round-trip.
        let len = if (normal.norm_squared() - 1.0).abs() <= 4.0 * f64::EPSILON { 1.0 } else { len };
        self.planes.push(HalfSpace { normal: Unit::new_unchecked(normal / len), offset: offset / len });
        Ok(())
    }

    /// Adds a point cloud: a ball of `radius` at every point. Builds its broadphase grid.
    ///
    /// # Errors
    /// [`SceneError::InvalidValue`] for a non-finite point (field `points`) or a negative, NaN or
    /// infinite radius.
    pub fn add_points(&mut self, points: &[Point3<f64>], radius: f64) -> Result<(), SceneError> {
        let i = self.clouds.len();
        radius_ok("points", i, "radius", radius)?;
        for p in points {
            finite_point("points", i, "points", p)?;
        }
        self.clouds.push(PointCloud::new(points.to_vec(), radius));
        Ok(())
    }

    /// The balls.
    pub fn spheres(&self) -> &[Sphere] {
        &self.spheres
    }

    /// The boxes.
    pub fn boxes(&self) -> &[Cuboid] {
        &self.boxes
    }

    /// The capsules.
    pub fn capsules(&self) -> &[Capsule] {
        &self.capsules
    }

    /// The cylinders.
    pub fn cylinders(&self) -> &[Cylinder] {
        &self.cylinders
    }

    /// The half-spaces.
    pub fn planes(&self) -> &[HalfSpace] {
        &self.planes
    }

    /// The point clouds.
    pub fn point_clouds(&self) -> &[PointCloud] {
        &self.clouds
    }

    /// The number of entries (a point cloud counts once).
    pub fn len(&self) -> usize {
        self.spheres.len()
            + self.boxes.len()
            + self.capsules.len()
            + self.cylinders.len()
            + self.planes.len()
            + self.clouds.len()
    }

    /// Whether the scene has no entry.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Reads a scene file: TOML if its name ends in `.json` is not the case, JSON if it does. CSV point
    /// files are found relative to the scene file's folder.
    ///
    /// # Errors
    /// [`SceneError::Io`] if a file cannot be read, [`SceneError::Malformed`] for bad TOML or JSON,
    /// and the entry errors of [`Scene::from_toml_str`].
    pub fn from_file(path: impl AsRef<Path>) -> Result<Self, SceneError> {
        let path = path.as_ref();
        let text = std::fs::read_to_string(path)
            .map_err(|e| SceneError::Io { path: path.to_path_buf(), message: e.to_string() })?;
        let dir = path.parent().map(Path::to_path_buf).unwrap_or_default();
        let is_json = path.extension().is_some_and(|e| e.eq_ignore_ascii_case("json"));
        let value = if is_json { parse_json(&text)? } else { parse_toml(&text)? };
        Scene::from_value(&value, &dir)
    }

    /// A scene from the text of a TOML scene file (CSV paths relative to the current folder).
    ///
    /// # Errors
    /// [`SceneError::Malformed`] for bad TOML; [`SceneError::UnknownKind`],
    /// [`SceneError::UnknownField`], [`SceneError::MissingField`], [`SceneError::WrongType`],
    /// [`SceneError::PointsSource`] and [`SceneError::InvalidValue`] naming the entry and field;
    /// [`SceneError::Io`] and [`SceneError::Csv`] for a point file.
    ///
    /// ```
    /// use kin_collision::{Scene, SceneError};
    ///
    /// let err = Scene::from_toml_str("[[sphere]]\ncenter = [0, 0, 0]\nradius = 0.1\n[[sphere]]\ncentre = [1, 0, 0]\nradius = 0.1")
    ///     .unwrap_err();
    /// assert_eq!(err, SceneError::UnknownField { kind: "sphere", index: 1, field: "centre".into() });
    /// ```
    pub fn from_toml_str(text: &str) -> Result<Self, SceneError> {
        Scene::from_value(&parse_toml(text)?, Path::new(""))
    }

    /// A scene from the text of a JSON scene file: as [`Scene::from_toml_str`].
    ///
    /// # Errors
    /// As [`Scene::from_toml_str`], with JSON's syntax.
    pub fn from_json_str(text: &str) -> Result<Self, SceneError> {
        Scene::from_value(&parse_json(text)?, Path::new(""))
    }

    /// The scene as a TOML scene file (point clouds written inline, quaternions normalised, planes with
    /// unit normals). [`Scene::from_toml_str`] reads it back equal.
    pub fn to_toml(&self) -> String {
        // A table of arrays of tables of numbers and arrays: always representable in TOML.
        toml::to_string(&self.to_value()).unwrap_or_default()
    }

    /// The scene as a JSON scene file (see [`Scene::to_toml`]).
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(&self.to_value()).unwrap_or_default()
    }

    /// Writes [`Scene::to_json`] if the name ends in `.json`, else [`Scene::to_toml`].
    ///
    /// # Errors
    /// [`SceneError::Io`] if the file cannot be written.
    pub fn write(&self, path: impl AsRef<Path>) -> Result<(), SceneError> {
        let path = path.as_ref();
        let is_json = path.extension().is_some_and(|e| e.eq_ignore_ascii_case("json"));
        let text = if is_json { self.to_json() } else { self.to_toml() };
        std::fs::write(path, text).map_err(|e| SceneError::Io { path: path.to_path_buf(), message: e.to_string() })
    }

    fn to_value(&self) -> Value {
        let p = |p: &Point3<f64>| json!([p.x, p.y, p.z]);
        let mut m = Map::new();
        let mut put = |k: &str, v: Vec<Value>| {
            if !v.is_empty() {
                m.insert(k.into(), Value::Array(v));
            }
        };
        put("sphere", self.spheres.iter().map(|s| json!({"center": p(&s.center), "radius": s.radius})).collect());
        put(
            "box",
            self.boxes
                .iter()
                .map(|b| {
                    let q = b.rotation.coords;
                    json!({"center": p(&b.center), "half_extents": [b.half_extents.x, b.half_extents.y, b.half_extents.z],
                           "rotation": [q.x, q.y, q.z, q.w]})
                })
                .collect(),
        );
        put("capsule", self.capsules.iter().map(|c| json!({"a": p(&c.a), "b": p(&c.b), "radius": c.radius})).collect());
        put(
            "cylinder",
            self.cylinders.iter().map(|c| json!({"a": p(&c.a), "b": p(&c.b), "radius": c.radius})).collect(),
        );
        put(
            "plane",
            self.planes
                .iter()
                .map(|h| json!({"normal": [h.normal.x, h.normal.y, h.normal.z], "offset": h.offset}))
                .collect(),
        );
        put(
            "points",
            self.clouds
                .iter()
                .map(|c| json!({"points": c.points().iter().map(p).collect::<Vec<_>>(), "radius": c.radius()}))
                .collect(),
        );
        Value::Object(m)
    }

    fn from_value(value: &Value, dir: &Path) -> Result<Self, SceneError> {
        let mut scene = Scene::new();
        let Value::Object(top) = value else {
            return Err(SceneError::Malformed { format: "scene", message: "the top level is not a table".into() });
        };
        // Kinds in a fixed order, so that indices are per kind whatever the file's order.
        for name in top.keys() {
            if !KINDS.contains(&name.as_str()) {
                return Err(SceneError::UnknownKind { name: name.clone() });
            }
        }
        for kind in KINDS {
            let Some(list) = top.get(kind) else { continue };
            let Value::Array(list) = list else {
                return Err(SceneError::UnknownKind { name: kind.to_string() });
            };
            for (index, entry) in list.iter().enumerate() {
                let e = Entry::new(kind, index, entry)?;
                match kind {
                    "sphere" => {
                        e.only(&["center", "radius"])?;
                        scene.add_sphere(e.point("center")?, e.number("radius")?)?;
                    }
                    "box" => {
                        e.only(&["center", "half_extents", "rotation"])?;
                        let rotation = if e.has("rotation") { Some(e.numbers::<4>("rotation")?) } else { None };
                        scene.add_box(e.point("center")?, e.point("half_extents")?.coords, rotation)?;
                    }
                    "capsule" => {
                        e.only(&["a", "b", "radius"])?;
                        scene.add_capsule(e.point("a")?, e.point("b")?, e.number("radius")?)?;
                    }
                    "cylinder" => {
                        e.only(&["a", "b", "radius"])?;
                        scene.add_cylinder(e.point("a")?, e.point("b")?, e.number("radius")?)?;
                    }
                    "plane" => {
                        e.only(&["normal", "offset"])?;
                        scene.add_plane(e.point("normal")?.coords, e.number("offset")?)?;
                    }
                    _ => {
                        e.only(&["points", "file", "radius"])?;
                        let radius = e.number("radius")?;
                        let points = match (e.has("points"), e.field("file")) {
                            (true, None) => e.point_list("points")?,
                            (false, Some(Value::String(f))) => read_csv(&dir.join(f))?,
                            (false, Some(_)) => {
                                return Err(SceneError::WrongType { kind, index, field: "file", expected: "a string" });
                            }
                            _ => return Err(SceneError::PointsSource { index }),
                        };
                        scene.add_points(&points, radius)?;
                    }
                }
            }
        }
        Ok(scene)
    }
}

/// The entry kinds, in the order they are read and written.
const KINDS: [&str; 6] = ["sphere", "box", "capsule", "cylinder", "plane", "points"];

fn parse_toml(text: &str) -> Result<Value, SceneError> {
    let v: toml::Table =
        toml::from_str(text).map_err(|e| SceneError::Malformed { format: "TOML", message: e.to_string() })?;
    serde_json::to_value(v).map_err(|e| SceneError::Malformed { format: "TOML", message: e.to_string() })
}

fn parse_json(text: &str) -> Result<Value, SceneError> {
    serde_json::from_str(text).map_err(|e| SceneError::Malformed { format: "JSON", message: e.to_string() })
}

/// One entry of a scene file, with its kind and index for error messages.
struct Entry<'a> {
    kind: &'static str,
    index: usize,
    map: &'a Map<String, Value>,
}

impl<'a> Entry<'a> {
    fn new(kind: &'static str, index: usize, v: &'a Value) -> Result<Self, SceneError> {
        match v {
            Value::Object(map) => Ok(Entry { kind, index, map }),
            _ => Err(SceneError::WrongType { kind, index, field: "(entry)", expected: "a table" }),
        }
    }

    fn only(&self, known: &[&str]) -> Result<(), SceneError> {
        match self.map.keys().find(|k| !known.contains(&k.as_str())) {
            Some(k) => Err(SceneError::UnknownField { kind: self.kind, index: self.index, field: k.clone() }),
            None => Ok(()),
        }
    }

    fn has(&self, field: &str) -> bool {
        self.map.contains_key(field)
    }

    fn field(&self, field: &str) -> Option<&'a Value> {
        self.map.get(field)
    }

    fn get(&self, field: &'static str) -> Result<&'a Value, SceneError> {
        self.map.get(field).ok_or(SceneError::MissingField { kind: self.kind, index: self.index, field })
    }

    fn wrong(&self, field: &'static str, expected: &'static str) -> SceneError {
        SceneError::WrongType { kind: self.kind, index: self.index, field, expected }
    }

    /// TOML's `nan` and `inf` reach the JSON tree as null (JSON has no such numbers).
    fn non_finite(&self, field: &'static str) -> SceneError {
        bad(self.kind, self.index, field, "is not finite")
    }

    fn number(&self, field: &'static str) -> Result<f64, SceneError> {
        match self.get(field)? {
            Value::Null => Err(self.non_finite(field)),
            v => v.as_f64().ok_or(self.wrong(field, "a number")),
        }
    }

    fn numbers<const K: usize>(&self, field: &'static str) -> Result<[f64; K], SceneError> {
        let expected = if K == 3 { "a list of 3 numbers" } else { "a list of 4 numbers" };
        let v = vector::<K>(self.get(field)?).ok_or(self.wrong(field, expected))?;
        if v.iter().any(|x| x.is_nan()) { Err(self.non_finite(field)) } else { Ok(v) }
    }

    fn point(&self, field: &'static str) -> Result<Point3<f64>, SceneError> {
        let [x, y, z] = self.numbers::<3>(field)?;
        Ok(Point3::new(x, y, z))
    }

    fn point_list(&self, field: &'static str) -> Result<Vec<Point3<f64>>, SceneError> {
        let expected = "a list of [x, y, z] lists";
        let Value::Array(list) = self.get(field)? else { return Err(self.wrong(field, expected)) };
        list.iter()
            .map(|v| vector::<3>(v).map(|[x, y, z]| Point3::new(x, y, z)).ok_or(self.wrong(field, expected)))
            .collect()
    }
}

fn vector<const K: usize>(v: &Value) -> Option<[f64; K]> {
    let Value::Array(a) = v else { return None };
    if a.len() != K {
        return None;
    }
    let mut out = [0.0; K];
    for (o, x) in out.iter_mut().zip(a) {
        // A null stands for a non-finite number (see `Entry::non_finite`); the caller refuses it.
        *o = if x.is_null() { f64::NAN } else { x.as_f64()? };
    }
    Some(out)
}

/// Reads a CSV file of `x,y,z` lines (blank lines, `#` comments and a non-numeric first line skipped).
fn read_csv(path: &Path) -> Result<Vec<Point3<f64>>, SceneError> {
    let path_buf = || PathBuf::from(path);
    let text =
        std::fs::read_to_string(path).map_err(|e| SceneError::Io { path: path_buf(), message: e.to_string() })?;
    let mut points = Vec::new();
    for (k, line) in text.lines().enumerate() {
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let fields: Vec<&str> = line.split(',').map(str::trim).collect();
        let parsed: Result<Vec<f64>, _> = fields.iter().map(|f| f.parse::<f64>()).collect();
        match parsed {
            Ok(v) if v.len() == 3 => points.push(Point3::new(v[0], v[1], v[2])),
            Ok(v) => {
                let problem = format!("expected 3 numbers x,y,z, found {}", v.len());
                return Err(SceneError::Csv { path: path_buf(), line: k + 1, problem });
            }
            Err(_) if points.is_empty() && fields.iter().all(|f| f.parse::<f64>().is_err()) => {} // a header
            Err(e) => return Err(SceneError::Csv { path: path_buf(), line: k + 1, problem: e.to_string() }),
        }
    }
    Ok(points)
}
