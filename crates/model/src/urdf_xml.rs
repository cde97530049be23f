//! A small URDF reader: the `<link>` and `<joint>` elements of a `<robot>` document as plain
//! structs, in document order, with nothing defaulted silently (a missing `<inertial>`,
//! `<axis>` or `<limit>` stays `None`). The mapping to a [`crate::Biped`] is `urdf.rs`.

use crate::ModelError;

/// A frame offset: `xyz` [m] and `rpy` [rad] (roll about x, pitch about y, yaw about z).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub(crate) struct XPose {
    pub(crate) xyz: [f64; 3],
    pub(crate) rpy: [f64; 3],
}

/// A link's `<inertial>`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct XInertial {
    pub(crate) origin: XPose,
    /// [kg]
    pub(crate) mass: f64,
    /// [kg m^2] `[[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]]` in the inertial frame.
    pub(crate) inertia: [[f64; 3]; 3],
}

/// One `<collision>` geometry: a box (its origin and size [m]) or something else.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum XGeometry {
    /// `<box size="x y z">` at `origin`.
    Box { origin: XPose, size: [f64; 3] },
    /// A mesh, cylinder or sphere: no sole to read.
    Other,
}

/// A `<link>`.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct XLink {
    pub(crate) name: String,
    pub(crate) inertial: Option<XInertial>,
    pub(crate) collisions: Vec<XGeometry>,
}

/// A joint's `<limit>`: every attribute optional.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub(crate) struct XLimit {
    pub(crate) lower: Option<f64>,
    pub(crate) upper: Option<f64>,
    pub(crate) effort: Option<f64>,
    pub(crate) velocity: Option<f64>,
}

/// A `<joint>`.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct XJoint {
    pub(crate) name: String,
    /// `revolute`, `continuous`, `prismatic`, `fixed`, `floating` or `planar`.
    pub(crate) kind: String,
    pub(crate) parent: String,
    pub(crate) child: String,
    pub(crate) origin: XPose,
    pub(crate) axis: Option<[f64; 3]>,
    pub(crate) limit: Option<XLimit>,
}

/// The document: links and joints in document order.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct XRobot {
    pub(crate) name: String,
    pub(crate) links: Vec<XLink>,
    pub(crate) joints: Vec<XJoint>,
}

fn err(message: String) -> ModelError {
    ModelError::Urdf { message }
}

/// Parses a URDF document. XML syntax errors keep roxmltree's line and column; bad numbers
/// and missing required attributes name the element (`joint `right_knee` <origin xyz>`).
pub(crate) fn read_robot(text: &str) -> Result<XRobot, ModelError> {
    let doc = roxmltree::Document::parse(text).map_err(|e| err(format!("not XML: {e}")))?;
    let root = doc.root_element();
    if root.tag_name().name() != "robot" {
        return Err(err(format!(
            "the root element is <{}>, expected <robot>",
            root.tag_name().name()
        )));
    }
    let mut robot = XRobot {
        name: root.attribute("name").unwrap_or("").to_string(),
        links: Vec::new(),
        joints: Vec::new(),
    };
    for node in root.children().filter(|n| n.is_element()) {
        match node.tag_name().name() {
            "link" => robot.links.push(read_link(node)?),
            "joint" => robot.joints.push(read_joint(node)?),
            _ => {}
        }
    }
    Ok(robot)
}

fn name_of(node: roxmltree::Node<'_, '_>, what: &str) -> Result<String, ModelError> {
    node.attribute("name")
        .map(str::to_string)
        .ok_or_else(|| err(format!("a <{what}> has no name attribute")))
}

fn child<'a, 'i>(node: roxmltree::Node<'a, 'i>, tag: &str) -> Option<roxmltree::Node<'a, 'i>> {
    node.children()
        .find(|n| n.is_element() && n.tag_name().name() == tag)
}

fn number(text: &str, at: &dyn Fn() -> String) -> Result<f64, ModelError> {
    let v: f64 = text
        .trim()
        .parse()
        .map_err(|_| err(format!("{}: `{text}` is not a number", at())))?;
    if v.is_finite() {
        Ok(v)
    } else {
        Err(err(format!("{}: `{text}` is not finite", at())))
    }
}

fn numbers<const N: usize>(text: &str, at: &dyn Fn() -> String) -> Result<[f64; N], ModelError> {
    let parts: Vec<&str> = text.split_whitespace().collect();
    if parts.len() != N {
        return Err(err(format!(
            "{}: `{text}` has {} numbers, expected {N}",
            at(),
            parts.len()
        )));
    }
    let mut out = [0.0; N];
    for (o, p) in out.iter_mut().zip(parts) {
        *o = number(p, at)?;
    }
    Ok(out)
}

/// An `<origin>` child (absent: identity; absent attributes: zero, as URDF says).
fn read_pose(node: roxmltree::Node<'_, '_>, owner: &str) -> Result<XPose, ModelError> {
    let Some(o) = child(node, "origin") else {
        return Ok(XPose::default());
    };
    let mut pose = XPose::default();
    if let Some(t) = o.attribute("xyz") {
        pose.xyz = numbers(t, &|| format!("{owner} <origin xyz>"))?;
    }
    if let Some(t) = o.attribute("rpy") {
        pose.rpy = numbers(t, &|| format!("{owner} <origin rpy>"))?;
    }
    Ok(pose)
}

fn required(node: roxmltree::Node<'_, '_>, attr: &str, at: &str) -> Result<f64, ModelError> {
    let t = node
        .attribute(attr)
        .ok_or_else(|| err(format!("{at} has no `{attr}` attribute")))?;
    number(t, &|| format!("{at} {attr}"))
}

fn read_link(node: roxmltree::Node<'_, '_>) -> Result<XLink, ModelError> {
    let name = name_of(node, "link")?;
    let owner = format!("link `{name}`");
    let inertial = match child(node, "inertial") {
        None => None,
        Some(i) => {
            let at = format!("{owner} <inertial>");
            let mass_node = child(i, "mass").ok_or_else(|| err(format!("{at} has no <mass>")))?;
            let mass = required(mass_node, "value", &format!("{at} <mass>"))?;
            let inn = child(i, "inertia").ok_or_else(|| err(format!("{at} has no <inertia>")))?;
            let at_i = format!("{at} <inertia>");
            let g = |a: &str| required(inn, a, &at_i);
            let (ixx, ixy, ixz, iyy, iyz, izz) = (
                g("ixx")?,
                g("ixy")?,
                g("ixz")?,
                g("iyy")?,
                g("iyz")?,
                g("izz")?,
            );
            Some(XInertial {
                origin: read_pose(i, &at)?,
                mass,
                inertia: [[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]],
            })
        }
    };
    let mut collisions = Vec::new();
    for c in node
        .children()
        .filter(|n| n.is_element() && n.tag_name().name() == "collision")
    {
        let at = format!("{owner} <collision>");
        let origin = read_pose(c, &at)?;
        let geometry = child(c, "geometry").and_then(|g| child(g, "box"));
        collisions.push(match geometry {
            Some(b) => {
                let size = b
                    .attribute("size")
                    .ok_or_else(|| err(format!("{at} <box> has no size")))?;
                XGeometry::Box {
                    origin,
                    size: numbers(size, &|| format!("{at} <box size>"))?,
                }
            }
            None => XGeometry::Other,
        });
    }
    Ok(XLink {
        name,
        inertial,
        collisions,
    })
}

fn read_joint(node: roxmltree::Node<'_, '_>) -> Result<XJoint, ModelError> {
    let name = name_of(node, "joint")?;
    let owner = format!("joint `{name}`");
    let kind = node
        .attribute("type")
        .ok_or_else(|| err(format!("{owner} has no type")))?
        .to_string();
    let link_of = |tag: &str| -> Result<String, ModelError> {
        child(node, tag)
            .and_then(|n| n.attribute("link"))
            .map(str::to_string)
            .ok_or_else(|| err(format!("{owner} has no <{tag} link=...>")))
    };
    let axis = match child(node, "axis").and_then(|a| a.attribute("xyz")) {
        Some(t) => Some(numbers(t, &|| format!("{owner} <axis xyz>"))?),
        None => None,
    };
    let limit = match child(node, "limit") {
        None => None,
        Some(l) => {
            let at = format!("{owner} <limit>");
            let opt = |a: &str| -> Result<Option<f64>, ModelError> {
                l.attribute(a)
                    .map(|t| number(t, &|| format!("{at} {a}")))
                    .transpose()
            };
            Some(XLimit {
                lower: opt("lower")?,
                upper: opt("upper")?,
                effort: opt("effort")?,
                velocity: opt("velocity")?,
            })
        }
    };
    Ok(XJoint {
        origin: read_pose(node, &owner)?,
        parent: link_of("parent")?,
        child: link_of("child")?,
        name,
        kind,
        axis,
        limit,
    })
}
