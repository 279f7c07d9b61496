//! Reading a URDF document as tolerantly as urdfdom (ROS's reader) does, for the parts kin uses.
//!
//! The `urdf-rs` parser is strict about every element, also the ones kinematics never reads: it refuses
//! an empty `<texture />` in a visual `<material>`, which urdfdom accepts (example-robot-data's iCub and
//! Romeo have them). So a document is first read as it is; if `urdf-rs` refuses it, it is read again
//! without its `<visual>` and `<collision>` elements and its top-level `<material>` elements (all
//! geometry and appearance, which a chain has no use for), and a warning says so. What kin does use
//! (links, joints, their origins, axes, limits and mimic tags) is read strictly either way.

use crate::UrdfError;

/// `xml` without the elements kinematics does not use: a link's `<visual>` and `<collision>`, and the
/// robot's own `<material>` (only visuals refer to materials), with how many of each were left out;
/// `None` if `xml` is not well-formed XML.
fn without_unused(xml: &str) -> Option<(String, [usize; 3])> {
    let doc = roxmltree::Document::parse(xml).ok()?;
    let mut out = String::with_capacity(xml.len());
    let mut counts = [0; 3];
    let mut at = 0;
    for node in doc.root_element().children().filter(roxmltree::Node::is_element) {
        let left_out: Vec<(usize, roxmltree::Node<'_, '_>)> = match node.tag_name().name() {
            "material" => vec![(2, node)],
            "link" => node
                .children()
                .filter_map(|c| match c.tag_name().name() {
                    "visual" => Some((0, c)),
                    "collision" => Some((1, c)),
                    _ => None,
                })
                .collect(),
            _ => Vec::new(),
        };
        for (kind, element) in left_out {
            let range = element.range();
            out.push_str(xml.get(at..range.start)?);
            at = range.end;
            counts[kind] += 1;
        }
    }
    out.push_str(xml.get(at..)?);
    Some((out, counts))
}

/// Reads `xml` with `urdf-rs`, and if that fails, again without the elements kinematics does not use.
/// Returns the robot and the warnings of the second reading (none when the first succeeds).
///
/// # Errors
/// [`UrdfError::Xml`] with the strict parser's message if the document is not well-formed XML, or if
/// it is refused again without those elements (the message is then about what kinematics uses).
pub(crate) fn robot(xml: &str) -> Result<(urdf_rs::Robot, Vec<String>), UrdfError> {
    let strict = match urdf_rs::read_from_string(xml) {
        Ok(robot) => return Ok((robot, Vec::new())),
        Err(e) => e.to_string(),
    };
    let Some((reduced, [visual, collision, material])) = without_unused(xml) else {
        return Err(UrdfError::Xml { message: strict });
    };
    if visual + collision + material == 0 {
        return Err(UrdfError::Xml { message: strict });
    }
    let robot = urdf_rs::read_from_string(&reduced).map_err(|e| UrdfError::Xml { message: e.to_string() })?;
    let warning = format!(
        "the strict URDF reader (urdf-rs) refused the document ({}); it was read again without its {visual} \
         <visual>, {collision} <collision> and {material} top-level <material> elements, which kinematics \
         does not use",
        strict.trim_end()
    );
    Ok((robot, vec![warning]))
}

#[cfg(test)]
mod tests {
    use super::without_unused;

    #[test]
    fn leaves_out_only_geometry_and_appearance() {
        let xml = r#"<robot name="r"><material name="m"><texture/></material>
            <link name="a"><inertial/><visual><material name="x"><texture/></material></visual>
            <collision><geometry/></collision></link><joint name="j" type="fixed"/></robot>"#;
        let (reduced, counts) = without_unused(xml).unwrap();
        assert_eq!(counts, [1, 1, 1]);
        assert_eq!(
            reduced.split_whitespace().collect::<String>(),
            r#"<robotname="r"><linkname="a"><inertial/></link><jointname="j"type="fixed"/></robot>"#
        );
        assert!(without_unused("<robot>").is_none());
    }
}
