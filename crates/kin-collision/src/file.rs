//! Sphere-model files: TOML and JSON, for users to inspect and hand-tune.
//!
//! The format (bodies with name, frame and `[x, y, z, r]` spheres; excluded pairs with reasons; ε)
//! is documented in the crate's README.

use serde::{Deserialize, Serialize};

use crate::{Body, BodyFrame, Exclusion, ExclusionReason, ModelError, Sphere, SphereModel};

#[derive(Debug, Serialize, Deserialize)]
#[serde(untagged)]
enum FrameEntry {
    Base(String),
    Link(usize),
}

#[derive(Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct BodyEntry {
    name: String,
    frame: FrameEntry,
    #[serde(default)]
    spheres: Vec<[f64; 4]>,
}

#[derive(Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct ExcludedEntry {
    a: String,
    b: String,
    reason: String,
}

#[derive(Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct ModelFile {
    overshoot: f64,
    #[serde(default)]
    body: Vec<BodyEntry>,
    #[serde(default)]
    excluded: Vec<ExcludedEntry>,
}

fn file_error(message: String) -> ModelError {
    ModelError::File { message }
}

impl SphereModel {
    fn to_file(&self) -> ModelFile {
        let name = |i: usize| self.bodies()[i].name.clone();
        ModelFile {
            overshoot: self.overshoot(),
            body: self
                .bodies()
                .iter()
                .map(|b| BodyEntry {
                    name: b.name.clone(),
                    frame: match b.frame {
                        BodyFrame::Base => FrameEntry::Base("base".to_owned()),
                        BodyFrame::Link(i) => FrameEntry::Link(i),
                    },
                    spheres: b.spheres.iter().map(|s| [s.center.x, s.center.y, s.center.z, s.radius]).collect(),
                })
                .collect(),
            excluded: self
                .excluded_pairs()
                .iter()
                .map(|e| ExcludedEntry { a: name(e.a), b: name(e.b), reason: e.reason.to_string() })
                .collect(),
        }
    }

    fn from_file(file: ModelFile) -> Result<Self, ModelError> {
        if !(file.overshoot.is_finite() && file.overshoot >= 0.0) {
            return Err(file_error(format!("`overshoot` is {}, not a finite non-negative number", file.overshoot)));
        }
        let mut bodies = Vec::with_capacity(file.body.len());
        for (i, entry) in file.body.into_iter().enumerate() {
            let at = format!("body {i} (`{}`)", entry.name);
            if bodies.iter().any(|b: &Body| b.name == entry.name) {
                return Err(file_error(format!("{at}: field `name`: a body of that name comes earlier")));
            }
            let frame = match entry.frame {
                FrameEntry::Base(s) if s == "base" => BodyFrame::Base,
                FrameEntry::Base(s) => {
                    return Err(file_error(format!(
                        "{at}: field `frame`: `{s}` is neither \"base\" nor a joint index"
                    )));
                }
                FrameEntry::Link(k) => BodyFrame::Link(k),
            };
            let mut spheres = Vec::with_capacity(entry.spheres.len());
            for (j, [x, y, z, r]) in entry.spheres.into_iter().enumerate() {
                if ![x, y, z].iter().all(|v| v.is_finite()) {
                    return Err(file_error(format!("{at}, sphere {j}: field `spheres`: the centre is not finite")));
                }
                if !(r.is_finite() && r >= 0.0) {
                    return Err(file_error(format!(
                        "{at}, sphere {j}: field `spheres`: radius {r} is not finite and non-negative"
                    )));
                }
                spheres.push(Sphere { center: nalgebra::Point3::new(x, y, z), radius: r });
            }
            bodies.push(Body { name: entry.name, frame, spheres });
        }
        let n = bodies.len();
        let mut excluded: Vec<Exclusion> = Vec::new();
        for (k, entry) in file.excluded.into_iter().enumerate() {
            let index = |field: &str, name: &str| {
                bodies
                    .iter()
                    .position(|b| b.name == name)
                    .ok_or_else(|| file_error(format!("excluded {k}: field `{field}`: unknown body `{name}`")))
            };
            let (a, b) = (index("a", &entry.a)?, index("b", &entry.b)?);
            if a == b {
                return Err(file_error(format!("excluded {k}: fields `a` and `b` name the same body `{}`", entry.a)));
            }
            let reason = match entry.reason.as_str() {
                "adjacent" => ExclusionReason::Adjacent,
                "always" => ExclusionReason::Always,
                "user" => ExclusionReason::User,
                other => {
                    return Err(file_error(format!(
                        "excluded {k}: field `reason`: `{other}` is not \"adjacent\", \"always\" or \"user\""
                    )));
                }
            };
            let (a, b) = (a.min(b), a.max(b));
            if excluded.iter().any(|e| (e.a, e.b) == (a, b)) {
                return Err(file_error(format!("excluded {k}: the pair `{}`, `{}` comes earlier", entry.a, entry.b)));
            }
            excluded.push(Exclusion { a, b, reason });
        }
        let checked = (0..n)
            .flat_map(|a| (a + 1..n).map(move |b| (a, b)))
            .filter(|&(a, b)| !excluded.iter().any(|e| (e.a, e.b) == (a, b)))
            .collect();
        Ok(SphereModel::from_parts(bodies, checked, excluded, file.overshoot))
    }

    /// The model as a TOML document (the format is in the crate's README).
    ///
    /// ```
    /// use kin_collision::{Body, BodyFrame, Sphere, SphereModel};
    /// let ball = Sphere { center: nalgebra::Point3::new(0.0, 0.0, 0.1), radius: 0.05 };
    /// let body = |name: &str, frame| Body { name: name.into(), frame, spheres: vec![ball] };
    /// let model = SphereModel::from_parts(vec![body("a", BodyFrame::Base), body("b", BodyFrame::Link(0))], vec![(0, 1)], vec![], 0.01);
    /// let text = model.to_toml();
    /// assert!(text.contains("spheres = [[0.0, 0.0, 0.1, 0.05]]"));
    /// assert_eq!(SphereModel::from_toml(&text)?, model);
    /// # Ok::<(), kin_collision::ModelError>(())
    /// ```
    pub fn to_toml(&self) -> String {
        // Every field is a string, a number or an array of them: serialisation cannot fail.
        toml::to_string(&self.to_file()).unwrap_or_default()
    }

    /// Reads a model from TOML (the format is in the crate's README). The checked pairs are every body
    /// pair not listed as excluded.
    ///
    /// # Errors
    /// [`ModelError::File`], naming the entry and field: malformed TOML or a missing field, an unknown
    /// field, a frame that is neither `"base"` nor an index, a non-finite centre, a negative or
    /// non-finite radius or overshoot, duplicate body names, an exclusion naming an unknown body or the
    /// same body twice, an unknown reason, a pair excluded twice.
    pub fn from_toml(text: &str) -> Result<Self, ModelError> {
        Self::from_file(toml::from_str(text).map_err(|e| file_error(e.to_string()))?)
    }

    /// The model as a JSON document (the same fields as [`SphereModel::to_toml`]).
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(&self.to_file()).unwrap_or_default()
    }

    /// Reads a model from JSON.
    ///
    /// # Errors
    /// As [`SphereModel::from_toml`].
    ///
    /// ```
    /// let json = r#"{"overshoot": 0.01, "body": [{"name": "a", "frame": "base", "spheres": [[0, 0, 0, -1]]}]}"#;
    /// let err = kin_collision::SphereModel::from_json(json).unwrap_err();
    /// assert!(err.to_string().contains("body 0 (`a`), sphere 0"));
    /// ```
    pub fn from_json(text: &str) -> Result<Self, ModelError> {
        Self::from_file(serde_json::from_str(text).map_err(|e| file_error(e.to_string()))?)
    }
}
