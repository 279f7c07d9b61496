//! Pictures of a sphere model: three orthographic views of the link geometry with the spheres over it.

use std::fmt::Write;

use kin_core::DynChain;
use nalgebra::{Isometry3, Point3, Vector3};

use crate::fit::covering_triangles;
use crate::{BodyFrame, ModelError, RobotGeometry, SphereModel};

/// Colours of the bodies' spheres, in turn.
const PALETTE: [&str; 10] =
    ["#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#17becf", "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22"];

/// Draws `model` at configuration `q` as an SVG document: front (x right, z up), side (y right, z up)
/// and top (x right, y up) orthographic views of the world frame, each with the link geometry's
/// triangles filled light grey and every sphere's outline in its body's colour, a title, and a legend
/// (bodies, sphere counts, ε). All views share one scale; the drawing is sized to hold everything.
///
/// # Errors
/// [`ModelError::Urdf`] if `q` does not have the chain's length.
///
/// ```
/// use kin_collision::{FitOptions, PairOptions, RobotGeometry, SphereModel, spheres_svg};
/// let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data");
/// let urdf = format!("{dir}/example-robot-data/robots/ur_description/urdf/ur5_robot.urdf");
/// let geometry = RobotGeometry::from_urdf_file(&urdf, "base_link", "tool0", &[dir.into()])?;
/// let chain = kin_urdf::load_dyn_chain::<f64>(&std::fs::read_to_string(&urdf)?, Some("base_link"), Some("tool0"))?;
/// let fit = FitOptions { max_spheres: Some(30), overshoot: None, resolution: 16 };
/// let model = SphereModel::build(&geometry, &chain, &fit, &PairOptions { samples: 10, ..Default::default() })?;
/// let svg = spheres_svg(&model, &geometry, &chain, &[0.0, -1.0, 1.0, 0.0, 1.0, 0.0], "UR5")?;
/// assert!(svg.starts_with("<svg") && svg.contains("front") && svg.contains("<circle"));
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn spheres_svg(
    model: &SphereModel,
    geometry: &RobotGeometry,
    chain: &DynChain<f64>,
    q: &[f64],
    title: &str,
) -> Result<String, ModelError> {
    let frames = chain.link_frames(q).map_err(kin_urdf::UrdfError::Chain)?;
    let pose = |frame: BodyFrame| match frame {
        BodyFrame::Base => Isometry3::identity(),
        BodyFrame::Link(i) => frames.get(i).copied().unwrap_or_else(Isometry3::identity),
    };
    let triangles: Vec<[Vector3<f64>; 3]> = geometry
        .bodies
        .iter()
        .flat_map(|b| {
            let p = pose(b.frame);
            covering_triangles(b).0.into_iter().map(move |t| t.map(|v| (p * Point3::from(v)).coords))
        })
        .collect();
    let spheres: Vec<(usize, Vector3<f64>, f64)> = model
        .bodies()
        .iter()
        .enumerate()
        .flat_map(|(i, b)| {
            let p = pose(b.frame);
            b.spheres.iter().map(move |s| (i, (p * s.center).coords, s.radius))
        })
        .collect();
    // The three views: (name, horizontal axis, vertical axis).
    let views = [("front (x right, z up)", 0, 2), ("side (y right, z up)", 1, 2), ("top (x right, y up)", 0, 1)];
    let mut lo = Vector3::repeat(f64::INFINITY);
    let mut hi = Vector3::repeat(f64::NEG_INFINITY);
    for t in &triangles {
        for v in t {
            lo = lo.inf(v);
            hi = hi.sup(v);
        }
    }
    for (_, c, r) in &spheres {
        lo = lo.inf(&(c - Vector3::repeat(*r)));
        hi = hi.sup(&(c + Vector3::repeat(*r)));
    }
    if !lo.iter().all(|x| x.is_finite()) {
        lo = Vector3::repeat(-0.5);
        hi = Vector3::repeat(0.5);
    }
    let extent = (hi - lo).max().max(1e-6);
    let panel = 380.0;
    let scale = panel / extent;
    let (margin, gap, header) = (20.0, 30.0, 50.0);
    let width = margin * 2.0 + views.iter().map(|(_, h, _)| (hi[*h] - lo[*h]) * scale).sum::<f64>() + gap * 2.0;
    let view_height = views.iter().map(|(_, _, v)| (hi[*v] - lo[*v]) * scale).fold(0.0, f64::max);
    let rows = model.bodies().len().div_ceil(3);
    let height = header + view_height + 30.0 + 18.0 * rows as f64 + margin;
    let mut svg = String::new();
    let _ = writeln!(
        svg,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{width:.0}" height="{height:.0}" viewBox="0 0 {width:.1} {height:.1}" font-family="sans-serif">"#
    );
    let _ = writeln!(svg, r#"<rect width="100%" height="100%" fill="white"/>"#);
    let total: usize = model.bodies().iter().map(|b| b.spheres.len()).sum();
    let _ = writeln!(
        svg,
        r#"<text x="{margin}" y="24" font-size="18">{} — {total} spheres, ε = {:.1} mm</text>"#,
        escape(title),
        model.overshoot() * 1000.0
    );
    let mut x0 = margin;
    for (name, h, v) in views {
        let w = (hi[h] - lo[h]) * scale;
        let to = |p: &Vector3<f64>| (x0 + (p[h] - lo[h]) * scale, header + view_height - (p[v] - lo[v]) * scale);
        let _ = writeln!(svg, r#"<text x="{x0:.1}" y="{:.1}" font-size="13">{name}</text>"#, header - 8.0);
        let _ = writeln!(svg, r##"<g fill="#d9d9d9" stroke="#d9d9d9" stroke-width="0.3">"##);
        for t in &triangles {
            let [a, b, c] = t.map(|p| to(&p));
            let _ = writeln!(
                svg,
                r#"<polygon points="{:.1},{:.1} {:.1},{:.1} {:.1},{:.1}"/>"#,
                a.0, a.1, b.0, b.1, c.0, c.1
            );
        }
        let _ = writeln!(svg, "</g>");
        let _ = writeln!(svg, r#"<g fill="none" stroke-width="1">"#);
        for (i, c, r) in &spheres {
            let (x, y) = to(c);
            let _ = writeln!(
                svg,
                r#"<circle cx="{x:.1}" cy="{y:.1}" r="{:.1}" stroke="{}"/>"#,
                r * scale,
                PALETTE[i % PALETTE.len()]
            );
        }
        let _ = writeln!(svg, "</g>");
        x0 += w + gap;
    }
    // Legend: three columns of bodies.
    let legend_y = header + view_height + 30.0;
    let column = (width - 2.0 * margin) / 3.0;
    for (i, b) in model.bodies().iter().enumerate() {
        let (x, y) = (margin + column * (i % 3) as f64, legend_y + 18.0 * (i / 3) as f64);
        let _ = writeln!(
            svg,
            r#"<circle cx="{:.1}" cy="{:.1}" r="5" fill="none" stroke="{}" stroke-width="2"/><text x="{:.1}" y="{:.1}" font-size="12">{} ({} spheres)</text>"#,
            x + 5.0,
            y - 4.0,
            PALETTE[i % PALETTE.len()],
            x + 15.0,
            y,
            escape(&b.name),
            b.spheres.len()
        );
    }
    svg.push_str("</svg>\n");
    Ok(svg)
}

/// Escapes text for SVG.
fn escape(text: &str) -> String {
    text.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;")
}
