//! A [`Biped`] from a URDF document: finds the planar seven-link biped in the link tree and
//! reads its masses, centres of mass, pitch inertias, link lengths, foot geometry and joint
//! limits. Parses a string; reading the file is the caller's business.
//!
//! The mapping rule (also `docs/method/model.md`):
//!
//! - The trunk is the first link, going down from the tree's root, with two or more movable
//!   (non-`fixed`) child joints; it must have exactly two, the hips. The links above it (the
//!   floating base, e.g. `world -> base_x (prismatic x) -> base_z (prismatic z) -> base_pitch
//!   (revolute y)`) must be massless and their joints planar (prismatic in x-z, revolute about
//!   y, `floating` or `planar`; a massless link's only `fixed` child joint is followed as well,
//!   walkspec's base being free in any case); a root that is the trunk itself implies a
//!   floating base.
//! - Each hip starts a chain of exactly three revolute (or continuous) joints, hip, knee and
//!   ankle, each about +y or -y; the link after the ankle is the foot and has no movable child.
//!   Right and left come from the hip joint's name (else the thigh link's): lower-cased, it
//!   contains `right` or has a token `r` (tokens split at any non-alphanumeric character:
//!   `r_hip`, `hip_r`, `leg.r.hip`), and likewise `left` / `l`.
//! - Everything is measured in the URDF's zero pose (every joint at 0), in world-aligned
//!   x-z coordinates: frames are composed along the joints' `<origin>`s. Link frames follow
//!   the model's: the trunk's and thigh's origin at the hip point, the shin's at the knee, the
//!   foot's at the ankle. The legs must be straight in that pose (knee straight below the hip,
//!   ankle straight below the knee, within [`PLANAR_TOLERANCE`]): the model's zero pose.
//! - Planar: every origin used has `|y|`, roll and yaw within [`PLANAR_TOLERANCE`], except
//!   the hips' `y` (the legs' lateral spacing, which the sagittal model does not see); every
//!   inertial origin has `|y|` within it.
//! - Masses from `<mass>`; centres of mass from `<inertial><origin xyz>`; the pitch inertia
//!   is `iyy` of the inertia tensor rotated by the inertial's `rpy` into the link frame
//!   (`(R I R^T)_yy`, which a further pitch of the link frame leaves unchanged).
//! - Heel and toe: the foot's `fixed` child frames whose link or joint name contains `heel`
//!   and `toe`; else the bounding box of the foot's `<collision><box>`es (sole at the lowest
//!   face, heel at the rearmost, toe at the foremost; the boxes must be axis-aligned in the
//!   zero pose). The heel and toe must be at one height (a flat sole).
//! - Trunk length (not a URDF quantity): a `fixed` child frame of the trunk named `*top*` or
//!   `*head*`, else the top of the trunk's collision boxes, else twice the height of its
//!   centre of mass above the hip point (a uniform trunk).
//! - Gravity is not in a URDF: [`URDF_GRAVITY`].
//! - The two legs must agree (lengths, masses, centres of mass, inertias, feet) within
//!   [`PLANAR_TOLERANCE`] relative: the model has two identical legs; the right leg's numbers
//!   are used.
//! - Joint limits (`<limit lower upper velocity effort>`) are kept per joint in
//!   [`UrdfRobot::limits`], sign-flipped for a joint about -y; a `continuous` joint has no
//!   position limit, and a missing attribute is unlimited (infinite).
//!
//! Joint and link order in the document does not matter. Every failure is a
//! [`ModelError::Urdf`] naming the link or joint.

use std::collections::HashMap;

use serde::{Deserialize, Serialize};

use crate::urdf_xml::{XGeometry, XInertial, XJoint, XLink, XPose, read_robot};
use crate::{Biped, Foot, JointName, Link, ModelError, NJ};

/// [m] or [rad] How far out of the sagittal plane an offset, an angle or an axis component may
/// be, and how far the legs may differ from each other or from straight.
pub const PLANAR_TOLERANCE: f64 = 1e-9;

/// [m/s^2] The gravity of a robot read from URDF (which has none).
pub const URDF_GRAVITY: f64 = 9.81;

/// One joint's limits from its URDF `<limit>`, in the model's sign convention (a rotation
/// about +y). Missing values are infinite.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct JointLimit {
    /// [rad] Lowest position (`-inf` for a continuous joint).
    pub lower: f64,
    /// [rad] Highest position (`inf` for a continuous joint).
    pub upper: f64,
    /// [rad/s] Largest speed.
    pub velocity: f64,
    /// [N m] Largest torque.
    pub effort: f64,
}

/// What a URDF document holds for walkspec: the robot description, the joints' limits and
/// names, and where each value came from.
#[derive(Debug, Clone, PartialEq)]
pub struct UrdfRobot {
    /// The `<robot name>`.
    pub name: String,
    /// The planar seven-link description.
    pub biped: Biped,
    /// The joints' limits in [`JointName::ALL`] order.
    pub limits: [JointLimit; NJ],
    /// The URDF joint names in [`JointName::ALL`] order.
    pub joints: [String; NJ],
    /// For each field of [`Biped`] (dotted path, e.g. `thigh.mass`), where its value came from.
    pub sources: Vec<(String, String)>,
}

fn err(message: String) -> ModelError {
    ModelError::Urdf { message }
}

/// A frame in the zero pose: world position `(x, z)` [m] and pitch [rad].
#[derive(Debug, Clone, Copy, Default)]
struct Frame {
    x: f64,
    z: f64,
    pitch: f64,
}

impl Frame {
    /// A point `(px, pz)` of this frame in world coordinates.
    fn point(&self, px: f64, pz: f64) -> [f64; 2] {
        let [dx, dz] = self.offset(px, pz);
        [self.x + dx, self.z + dz]
    }

    /// The world-aligned offset of the point `(px, pz)` of this frame from its origin
    /// (relative quantities are taken this way, never as differences of world positions,
    /// so that a frame without pitch reads the file's numbers bit for bit).
    fn offset(&self, px: f64, pz: f64) -> [f64; 2] {
        if self.pitch == 0.0 {
            return [px, pz];
        }
        let (s, c) = self.pitch.sin_cos();
        [px * c + pz * s, -px * s + pz * c]
    }

    /// The child frame at `origin` (its roll and yaw already checked to be zero).
    fn then(&self, origin: &XPose) -> Frame {
        let [x, z] = self.point(origin.xyz[0], origin.xyz[2]);
        Frame {
            x,
            z,
            pitch: self.pitch + origin.rpy[1],
        }
    }
}

/// Checks that an origin stays in the sagittal plane (`allow_y`: the hips' lateral offset).
fn planar_origin(origin: &XPose, owner: &str, allow_y: bool) -> Result<(), ModelError> {
    let t = PLANAR_TOLERANCE;
    if !allow_y && origin.xyz[1].abs() > t {
        return Err(err(format!(
            "not planar: {owner} <origin> is {} m out of the x-z plane (y), beyond {t} m",
            origin.xyz[1]
        )));
    }
    if origin.rpy[0].abs() > t || origin.rpy[2].abs() > t {
        return Err(err(format!(
            "not planar: {owner} <origin rpy> turns out of the x-z plane (roll {}, yaw {} rad; only pitch is allowed)",
            origin.rpy[0], origin.rpy[2]
        )));
    }
    Ok(())
}

/// The unit axis of a joint; `None` when it has none.
fn unit_axis(joint: &XJoint) -> Result<[f64; 3], ModelError> {
    let a = joint.axis.ok_or_else(|| {
        err(format!(
            "not planar: joint `{}` has no <axis> (URDF's default is x); give <axis xyz=\"0 1 0\"/>",
            joint.name
        ))
    })?;
    let n = (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt();
    if n == 0.0 {
        return Err(err(format!("joint `{}` has a zero <axis>", joint.name)));
    }
    Ok([a[0] / n, a[1] / n, a[2] / n])
}

/// +1 or -1: the joint turns about +y or -y.
fn pitch_axis(joint: &XJoint) -> Result<f64, ModelError> {
    let a = unit_axis(joint)?;
    if a[0].abs() > PLANAR_TOLERANCE || a[2].abs() > PLANAR_TOLERANCE {
        return Err(err(format!(
            "not planar: joint `{}` turns about ({} {} {}), not the y axis",
            joint.name, a[0], a[1], a[2]
        )));
    }
    Ok(a[1].signum())
}

/// `iyy` of the inertia tensor rotated by `rpy` (`R = Rz(yaw) Ry(pitch) Rx(roll)`).
fn pitch_inertia(inertial: &XInertial) -> f64 {
    let [r, p, y] = inertial.origin.rpy;
    let (sr, cr) = r.sin_cos();
    let (sp, cp) = p.sin_cos();
    let (sy, cy) = y.sin_cos();
    // Row y of R = Rz Ry Rx.
    let row = [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr];
    let i = &inertial.inertia;
    let mut out = 0.0;
    for a in 0..3 {
        for b in 0..3 {
            out += row[a] * i[a][b] * row[b];
        }
    }
    out
}

fn side_of(names: [&str; 2]) -> Option<JointSide> {
    for name in names {
        let lower = name.to_ascii_lowercase();
        let tokens: Vec<&str> = lower.split(|c: char| !c.is_ascii_alphanumeric()).collect();
        let right = lower.contains("right") || tokens.contains(&"r");
        let left = lower.contains("left") || tokens.contains(&"l");
        match (right, left) {
            (true, false) => return Some(JointSide::Right),
            (false, true) => return Some(JointSide::Left),
            _ => {}
        }
    }
    None
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum JointSide {
    Right,
    Left,
}

/// The tree: links by name, each link's parent joint and child joints (document order).
struct Tree<'a> {
    links: HashMap<&'a str, &'a XLink>,
    parent: HashMap<&'a str, &'a XJoint>,
    children: HashMap<&'a str, Vec<&'a XJoint>>,
}

impl<'a> Tree<'a> {
    fn new(links: &'a [XLink], joints: &'a [XJoint]) -> Result<Tree<'a>, ModelError> {
        let mut tree = Tree {
            links: HashMap::new(),
            parent: HashMap::new(),
            children: HashMap::new(),
        };
        for l in links {
            if tree.links.insert(&l.name, l).is_some() {
                return Err(err(format!("two links are named `{}`", l.name)));
            }
        }
        for j in joints {
            for (role, link) in [("parent", &j.parent), ("child", &j.child)] {
                if !tree.links.contains_key(link.as_str()) {
                    return Err(err(format!(
                        "joint `{}` names {role} link `{link}`, which is not in the file",
                        j.name
                    )));
                }
            }
            if let Some(other) = tree.parent.insert(&j.child, j) {
                return Err(err(format!(
                    "wrong topology: link `{}` is the child of two joints, `{}` and `{}`",
                    j.child, other.name, j.name
                )));
            }
            tree.children.entry(&j.parent).or_default().push(j);
        }
        Ok(tree)
    }

    fn moving(&self, link: &str) -> Vec<&'a XJoint> {
        self.children
            .get(link)
            .map(|c| c.iter().copied().filter(|j| j.kind != "fixed").collect())
            .unwrap_or_default()
    }

    fn fixed(&self, link: &str) -> Vec<&'a XJoint> {
        self.children
            .get(link)
            .map(|c| c.iter().copied().filter(|j| j.kind == "fixed").collect())
            .unwrap_or_default()
    }

    fn link(&self, name: &str) -> &'a XLink {
        self.links[name]
    }
}

fn names(joints: &[&XJoint]) -> String {
    joints
        .iter()
        .map(|j| format!("`{}`", j.name))
        .collect::<Vec<_>>()
        .join(", ")
}

fn mass_of(link: &XLink) -> f64 {
    link.inertial.map_or(0.0, |i| i.mass)
}

/// A body link's inertial, required, with positive mass and a planar centre of mass.
fn inertial_of<'a>(link: &'a XLink, role: &str) -> Result<&'a XInertial, ModelError> {
    let i = link.inertial.as_ref().ok_or_else(|| {
        err(format!(
            "missing inertial: link `{}` (the {role}) has no <inertial>; the model needs its mass, centre of mass and pitch inertia",
            link.name
        ))
    })?;
    if i.mass <= 0.0 {
        return Err(err(format!(
            "link `{}` (the {role}) has mass {} kg: must be > 0",
            link.name, i.mass
        )));
    }
    if i.origin.xyz[1].abs() > PLANAR_TOLERANCE {
        return Err(err(format!(
            "not planar: link `{}` has its centre of mass {} m out of the x-z plane (y), beyond {PLANAR_TOLERANCE} m",
            link.name, i.origin.xyz[1]
        )));
    }
    let iyy = pitch_inertia(i);
    if iyy <= 0.0 {
        return Err(err(format!(
            "link `{}` (the {role}) has pitch inertia iyy = {iyy} kg m^2: must be > 0",
            link.name
        )));
    }
    Ok(i)
}

/// The links hanging on fixed joints below a body link must carry no mass (they are frames).
fn no_fixed_mass(tree: &Tree<'_>, link: &XLink) -> Result<(), ModelError> {
    for j in tree.fixed(&link.name) {
        let m = mass_of(tree.link(&j.child));
        if m != 0.0 {
            return Err(err(format!(
                "link `{}` hangs on fixed joint `{}` below `{}` with mass {m} kg: merge it into `{}` (fixed links are read as frames only)",
                j.child, j.name, link.name, link.name
            )));
        }
    }
    Ok(())
}

/// One leg's numbers, relative to its proximal joints, in the zero pose.
#[derive(Debug, Clone)]
struct Leg {
    side: JointSide,
    hip_point: [f64; 2],
    /// [m] The hip joint's origin in the trunk frame.
    hip_local: [f64; 2],
    joints: [String; 3],
    limits: [JointLimit; 3],
    links: [String; 3],
    thigh: Link,
    shin: Link,
    foot: Foot,
    sole_source: String,
}

fn limit_of(joint: &XJoint, sign: f64) -> JointLimit {
    let l = joint.limit.unwrap_or_default();
    let (mut lower, mut upper) = if joint.kind == "continuous" {
        (f64::NEG_INFINITY, f64::INFINITY)
    } else {
        (
            l.lower.unwrap_or(f64::NEG_INFINITY),
            l.upper.unwrap_or(f64::INFINITY),
        )
    };
    if sign < 0.0 {
        (lower, upper) = (-upper, -lower);
    }
    JointLimit {
        lower,
        upper,
        velocity: l.velocity.unwrap_or(f64::INFINITY),
        effort: l.effort.unwrap_or(f64::INFINITY),
    }
}

fn link_numbers(link: &XLink, frame: Frame, role: &str, length: f64) -> Result<Link, ModelError> {
    let i = inertial_of(link, role)?;
    Ok(Link {
        length,
        mass: i.mass,
        inertia: pitch_inertia(i),
        com: frame.offset(i.origin.xyz[0], i.origin.xyz[2]),
    })
}

/// Follows one leg from its hip joint.
fn read_leg(tree: &Tree<'_>, hip: &XJoint, trunk: Frame) -> Result<Leg, ModelError> {
    let thigh_link = tree.link(&hip.child);
    let side = side_of([&hip.name, &thigh_link.name]).ok_or_else(|| {
        err(format!(
            "cannot tell right from left: hip joint `{}` (thigh `{}`): put `right`/`left`, `r_`/`l_` or `_r`/`_l` in the name",
            hip.name, thigh_link.name
        ))
    })?;
    let mut joints = [hip, hip, hip];
    let mut links = [thigh_link, thigh_link, thigh_link];
    for (k, what) in [(1, "knee"), (2, "ankle")] {
        let above = links[k - 1];
        let moving = tree.moving(&above.name);
        if moving.len() != 1 {
            return Err(err(format!(
                "wrong topology: link `{}` has {} movable child joints{}{}: expected one, the {what}",
                above.name,
                moving.len(),
                if moving.is_empty() { "" } else { " " },
                names(&moving)
            )));
        }
        joints[k] = moving[0];
        links[k] = tree.link(&moving[0].child);
    }
    let foot_link = links[2];
    let below = tree.moving(&foot_link.name);
    if !below.is_empty() {
        return Err(err(format!(
            "wrong topology: foot `{}` (after joint `{}`) has movable child joints {}: a leg is three revolute joints, hip, knee, ankle",
            foot_link.name,
            joints[2].name,
            names(&below)
        )));
    }
    let mut signs = [1.0; 3];
    for (k, j) in joints.iter().enumerate() {
        if j.kind != "revolute" && j.kind != "continuous" {
            return Err(err(format!(
                "wrong topology: joint `{}` ({}) is `{}`: expected a revolute joint",
                j.name,
                JointKindLabel(k),
                j.kind
            )));
        }
        planar_origin(&j.origin, &format!("joint `{}`", j.name), k == 0)?;
        signs[k] = pitch_axis(j)?;
    }
    for l in links {
        no_fixed_mass(tree, l)?;
    }
    let f_thigh = trunk.then(&joints[0].origin);
    let f_shin = f_thigh.then(&joints[1].origin);
    let f_foot = f_shin.then(&joints[2].origin);
    let hip_point = [f_thigh.x, f_thigh.z];
    // The distal joint's offset from the proximal one, in the proximal link's frame.
    let straight = |upper: &XJoint, lower: &XJoint, a: Frame| -> Result<f64, ModelError> {
        let [dx, dz] = a.offset(lower.origin.xyz[0], lower.origin.xyz[2]);
        if dx.abs() > PLANAR_TOLERANCE || dz >= 0.0 {
            return Err(err(format!(
                "joint `{}` is at ({dx}, {dz}) m from joint `{}` in the zero pose: the model needs it straight below (the legs straight when every joint is at 0)",
                lower.name, upper.name
            )));
        }
        Ok(-dz)
    };
    let l_th = straight(joints[0], joints[1], f_thigh)?;
    let l_sh = straight(joints[1], joints[2], f_shin)?;
    let thigh = link_numbers(links[0], f_thigh, "thigh", l_th)?;
    let shin = link_numbers(links[1], f_shin, "shin", l_sh)?;
    let fi = inertial_of(foot_link, "foot")?;
    let fc = f_foot.offset(fi.origin.xyz[0], fi.origin.xyz[2]);
    let ([hx, hz], [tx, tz], sole_source) = sole(tree, foot_link, f_foot)?;
    if (hz - tz).abs() > PLANAR_TOLERANCE {
        return Err(err(format!(
            "foot `{}`: heel {hz} m and toe {tz} m below the ankle differ: the sole must be flat in the zero pose",
            foot_link.name
        )));
    }
    if !(hx < 0.0 && tx > 0.0 && hz < 0.0) {
        return Err(err(format!(
            "foot `{}`: heel at ({hx}, {hz}) m and toe at ({tx}, {tz}) m from the ankle: the heel must be behind, the toe ahead of and both below the ankle",
            foot_link.name
        )));
    }
    let foot = Foot {
        mass: fi.mass,
        inertia: pitch_inertia(fi),
        com: fc,
        ankle_height: -hz,
        heel_length: -hx,
        toe_length: tx,
    };
    Ok(Leg {
        side,
        hip_point,
        hip_local: [joints[0].origin.xyz[0], joints[0].origin.xyz[2]],
        joints: joints.map(|j| j.name.clone()),
        limits: [0, 1, 2].map(|k| limit_of(joints[k], signs[k])),
        links: links.map(|l| l.name.clone()),
        thigh,
        shin,
        foot,
        sole_source,
    })
}

struct JointKindLabel(usize);

impl std::fmt::Display for JointKindLabel {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(["hip", "knee", "ankle"][self.0])
    }
}

/// The fixed child frames of `link` whose link or joint name contains `word`.
fn named_frames<'a>(tree: &Tree<'a>, link: &XLink, words: &[&str]) -> Vec<&'a XJoint> {
    tree.fixed(&link.name)
        .into_iter()
        .filter(|j| {
            let (a, b) = (j.name.to_ascii_lowercase(), j.child.to_ascii_lowercase());
            words.iter().any(|w| a.contains(w) || b.contains(w))
        })
        .collect()
}

/// The bounding box `[x_min, x_max, z_min, z_max]` of a link's collision boxes in the world,
/// `None` when it has none; an error if one is tilted.
/// The bounds are offsets from the link frame's point `about`.
fn box_bounds(link: &XLink, frame: Frame, about: [f64; 2]) -> Result<Option<[f64; 4]>, ModelError> {
    let mut out: Option<[f64; 4]> = None;
    for g in &link.collisions {
        let XGeometry::Box { origin, size } = g else {
            continue;
        };
        planar_origin(origin, &format!("link `{}` <collision>", link.name), false)?;
        if (frame.pitch + origin.rpy[1]).abs() > PLANAR_TOLERANCE {
            return Err(err(format!(
                "link `{}`: its collision box is pitched by {} rad in the zero pose: only axis-aligned boxes give a sole",
                link.name,
                frame.pitch + origin.rpy[1]
            )));
        }
        let [cx, cz] = frame.offset(origin.xyz[0] - about[0], origin.xyz[2] - about[1]);
        let (hx, hz) = (size[0] / 2.0, size[2] / 2.0);
        let b = [cx - hx, cx + hx, cz - hz, cz + hz];
        out = Some(match out {
            None => b,
            Some(o) => [
                o[0].min(b[0]),
                o[1].max(b[1]),
                o[2].min(b[2]),
                o[3].max(b[3]),
            ],
        });
    }
    Ok(out)
}

/// Heel and toe points relative to the ankle (zero pose, world-aligned) and where they came
/// from.
fn sole(
    tree: &Tree<'_>,
    foot: &XLink,
    frame: Frame,
) -> Result<([f64; 2], [f64; 2], String), ModelError> {
    let heels = named_frames(tree, foot, &["heel"]);
    let toes = named_frames(tree, foot, &["toe"]);
    for (what, list) in [("heel", &heels), ("toe", &toes)] {
        if list.len() > 1 {
            return Err(err(format!(
                "foot `{}` has {} {what} frames ({}): expected one",
                foot.name,
                list.len(),
                names(list)
            )));
        }
    }
    match (heels.first(), toes.first()) {
        (Some(h), Some(t)) => {
            for j in [h, t] {
                planar_origin(&j.origin, &format!("joint `{}`", j.name), false)?;
            }
            Ok((
                frame.offset(h.origin.xyz[0], h.origin.xyz[2]),
                frame.offset(t.origin.xyz[0], t.origin.xyz[2]),
                format!("fixed frames `{}` and `{}`", h.child, t.child),
            ))
        }
        (Some(j), None) | (None, Some(j)) => Err(err(format!(
            "foot `{}` has one contact frame, `{}`, but not the other: give both a *heel* and a *toe* frame",
            foot.name, j.child
        ))),
        (None, None) => match box_bounds(foot, frame, [0.0, 0.0])? {
            Some([x0, x1, z0, _]) => Ok((
                [x0, z0],
                [x1, z0],
                format!("the collision box of `{}`", foot.name),
            )),
            None => {
                let what = if foot.collisions.is_empty() {
                    "no collision geometry"
                } else {
                    "only mesh (or round) collision geometry"
                };
                Err(err(format!(
                    "foot `{}` has {what} and no heel or toe frames: no way to find heel and toe; add fixed child links named *heel* and *toe*, or a <collision><box>",
                    foot.name
                )))
            }
        },
    }
}

fn differs(a: f64, b: f64) -> bool {
    (a - b).abs() > PLANAR_TOLERANCE * 1f64.max(a.abs()).max(b.abs())
}

/// Checks the two legs are the same; names the first difference.
fn same_legs(r: &Leg, l: &Leg) -> Result<(), ModelError> {
    let quantities = |leg: &Leg| -> Vec<(&'static str, usize, f64)> {
        let (t, s, f) = (&leg.thigh, &leg.shin, &leg.foot);
        vec![
            ("thigh length", 0, t.length),
            ("thigh mass", 0, t.mass),
            ("thigh pitch inertia", 0, t.inertia),
            ("thigh centre of mass x", 0, t.com[0]),
            ("thigh centre of mass z", 0, t.com[1]),
            ("shin length", 1, s.length),
            ("shin mass", 1, s.mass),
            ("shin pitch inertia", 1, s.inertia),
            ("shin centre of mass x", 1, s.com[0]),
            ("shin centre of mass z", 1, s.com[1]),
            ("foot mass", 2, f.mass),
            ("foot pitch inertia", 2, f.inertia),
            ("foot centre of mass x", 2, f.com[0]),
            ("foot centre of mass z", 2, f.com[1]),
            ("ankle height", 2, f.ankle_height),
            ("heel length", 2, f.heel_length),
            ("toe length", 2, f.toe_length),
        ]
    };
    for ((what, k, a), (_, _, b)) in quantities(r).into_iter().zip(quantities(l)) {
        if differs(a, b) {
            return Err(err(format!(
                "the legs differ: {what} is {a} (right, link `{}`) but {b} (left, link `{}`); the model has two identical legs",
                r.links[k], l.links[k]
            )));
        }
    }
    for c in 0..2 {
        if differs(r.hip_point[c], l.hip_point[c]) {
            return Err(err(format!(
                "the hips differ: joints `{}` and `{}` are at ({}, {}) and ({}, {}) m in x-z: the model has one hip point",
                r.joints[0],
                l.joints[0],
                r.hip_point[0],
                r.hip_point[1],
                l.hip_point[0],
                l.hip_point[1]
            )));
        }
    }
    Ok(())
}

/// Reads a URDF document into a [`UrdfRobot`] by the rule of this module's documentation.
///
/// ```
/// let text = include_str!("../../../fixtures/robots/biped7.urdf");
/// let robot = walkspec_model::biped_from_urdf_str(text)?;
/// assert!((robot.biped.trunk.mass - 36.0).abs() < 1e-12);
/// # Ok::<(), walkspec_model::ModelError>(())
/// ```
pub fn biped_from_urdf_str(text: &str) -> Result<UrdfRobot, ModelError> {
    let doc = read_robot(text)?;
    let tree = Tree::new(&doc.links, &doc.joints)?;
    let roots: Vec<&XLink> = doc
        .links
        .iter()
        .filter(|l| !tree.parent.contains_key(l.name.as_str()))
        .collect();
    let root = match roots.as_slice() {
        [r] => *r,
        [] => {
            return Err(err(
                "wrong topology: no root link (the joints form a loop)".into()
            ));
        }
        many => {
            let list: Vec<String> = many.iter().map(|l| format!("`{}`", l.name)).collect();
            return Err(err(format!(
                "wrong topology: {} root links ({}): expected one tree",
                many.len(),
                list.join(", ")
            )));
        }
    };
    // Down the floating base to the trunk.
    let mut link = root;
    let mut frame = Frame::default();
    let hips = loop {
        let moving = tree.moving(&link.name);
        if moving.len() >= 2 {
            break moving;
        }
        let fixed = tree.fixed(&link.name);
        let Some(j) = moving.first().or(match fixed.as_slice() {
            // A massless link fixed to the next one (`world` bolted to `base_link`): walkspec's
            // base is free anyway, so the fixed joint is followed like a base joint.
            [only] if moving.is_empty() && mass_of(link) == 0.0 => Some(only),
            _ => None,
        }) else {
            return Err(err(format!(
                "wrong topology: no link with two movable child joints (the hips) below root `{}`; the chain ends at link `{}`",
                root.name, link.name
            )));
        };
        if mass_of(link) != 0.0 {
            return Err(err(format!(
                "wrong topology: link `{}` above the trunk has mass {} kg but only one movable child joint (`{}`): the floating base's links must be massless, and the trunk has two hips",
                link.name,
                mass_of(link),
                j.name
            )));
        }
        planar_origin(&j.origin, &format!("joint `{}`", j.name), false)?;
        match j.kind.as_str() {
            "prismatic" => {
                let a = unit_axis(j)?;
                if a[1].abs() > PLANAR_TOLERANCE {
                    return Err(err(format!(
                        "not planar: base joint `{}` slides along ({} {} {}), out of the x-z plane",
                        j.name, a[0], a[1], a[2]
                    )));
                }
            }
            "revolute" | "continuous" => {
                pitch_axis(j)?;
            }
            "floating" | "planar" | "fixed" => {}
            other => {
                return Err(err(format!(
                    "wrong topology: base joint `{}` is `{other}`",
                    j.name
                )));
            }
        }
        frame = frame.then(&j.origin);
        link = tree.link(&j.child);
    };
    let trunk_link = link;
    if hips.len() != 2 {
        return Err(err(format!(
            "wrong topology: trunk `{}` has {} movable child joints ({}): expected two, the hips",
            trunk_link.name,
            hips.len(),
            names(&hips)
        )));
    }
    no_fixed_mass(&tree, trunk_link)?;
    let a = read_leg(&tree, hips[0], frame)?;
    let b = read_leg(&tree, hips[1], frame)?;
    let (right, left) = match (a.side, b.side) {
        (JointSide::Right, JointSide::Left) => (a, b),
        (JointSide::Left, JointSide::Right) => (b, a),
        _ => {
            return Err(err(format!(
                "cannot tell right from left: hip joints `{}` and `{}` are both on the {} side",
                a.joints[0],
                b.joints[0],
                if a.side == JointSide::Right {
                    "right"
                } else {
                    "left"
                }
            )));
        }
    };
    same_legs(&right, &left)?;
    let hip = right.hip_local;
    let ti = inertial_of(trunk_link, "trunk")?;
    let trunk_com = frame.offset(ti.origin.xyz[0] - hip[0], ti.origin.xyz[2] - hip[1]);
    let tn = &trunk_link.name;
    let (trunk_length, length_source) = {
        let tops = named_frames(&tree, trunk_link, &["top", "head"]);
        if let Some(j) = tops.first() {
            planar_origin(&j.origin, &format!("joint `{}`", j.name), false)?;
            (
                frame.offset(j.origin.xyz[0] - hip[0], j.origin.xyz[2] - hip[1])[1],
                format!("height of fixed frame `{}` above the hip point", j.child),
            )
        } else if let Some([_, _, _, z1]) = box_bounds(trunk_link, frame, hip)? {
            (
                z1,
                format!("top of the collision box of `{tn}` above the hip point"),
            )
        } else {
            (
                2.0 * trunk_com[1],
                format!(
                    "twice the height of the centre of mass of `{tn}` above the hip point (no *top*/*head* frame, no collision box)"
                ),
            )
        }
    };
    let biped = Biped {
        gravity: URDF_GRAVITY,
        trunk: Link {
            length: trunk_length,
            mass: ti.mass,
            inertia: pitch_inertia(ti),
            com: trunk_com,
        },
        thigh: right.thigh,
        shin: right.shin,
        foot: right.foot,
    };
    biped.validate()?;
    let [rt, rs, rf] = &right.links;
    let [hr, kr, ar] = &right.joints;
    let inertia = |l: &str| format!("link `{l}` <inertia> iyy (rotated by its <inertial> rpy)");
    let sources = vec![
        (
            "gravity",
            "not in a URDF: the standard 9.81 m/s^2".to_string(),
        ),
        ("trunk.length", length_source),
        ("trunk.mass", format!("link `{tn}` <mass>")),
        ("trunk.inertia", inertia(tn)),
        (
            "trunk.com",
            format!("link `{tn}` <inertial> origin, from the hip point (joint `{hr}`)"),
        ),
        ("thigh.length", format!("joint `{kr}` below joint `{hr}`")),
        ("thigh.mass", format!("link `{rt}` <mass>")),
        ("thigh.inertia", inertia(rt)),
        (
            "thigh.com",
            format!("link `{rt}` <inertial> origin, from joint `{hr}`"),
        ),
        ("shin.length", format!("joint `{ar}` below joint `{kr}`")),
        ("shin.mass", format!("link `{rs}` <mass>")),
        ("shin.inertia", inertia(rs)),
        (
            "shin.com",
            format!("link `{rs}` <inertial> origin, from joint `{kr}`"),
        ),
        ("foot.mass", format!("link `{rf}` <mass>")),
        ("foot.inertia", inertia(rf)),
        (
            "foot.com",
            format!("link `{rf}` <inertial> origin, from joint `{ar}`"),
        ),
        (
            "foot.ankle_height",
            format!("{}: depth below joint `{ar}`", right.sole_source),
        ),
        (
            "foot.heel_length",
            format!("{}: heel behind joint `{ar}`", right.sole_source),
        ),
        (
            "foot.toe_length",
            format!("{}: toe ahead of joint `{ar}`", right.sole_source),
        ),
    ]
    .into_iter()
    .map(|(k, v)| (k.to_string(), v))
    .collect();
    Ok(UrdfRobot {
        name: doc.name,
        biped,
        limits: [
            right.limits[0],
            right.limits[1],
            right.limits[2],
            left.limits[0],
            left.limits[1],
            left.limits[2],
        ],
        joints: [
            right.joints[0].clone(),
            right.joints[1].clone(),
            right.joints[2].clone(),
            left.joints[0].clone(),
            left.joints[1].clone(),
            left.joints[2].clone(),
        ],
        sources,
    })
}

impl UrdfRobot {
    /// Where a field's value came from (`trunk.mass`, ...), if recorded.
    pub fn source(&self, field: &str) -> Option<&str> {
        self.sources
            .iter()
            .find(|(k, _)| k == field)
            .map(|(_, v)| v.as_str())
    }

    /// The robot file (RON, as [`Biped::from_ron_str`] reads it) with a comment on each value
    /// saying where it came from, and the joint limits as comments. `file` is the URDF's name
    /// as the header shows it.
    pub fn to_commented_ron(&self, file: &str) -> String {
        let b = &self.biped;
        let s = |k: &str| self.source(k).unwrap_or("").to_string();
        let link = |name: &str, l: &Link| -> String {
            format!(
                "    {name}: (\n        length: {:?},   // [m] {}\n        mass: {:?},   // [kg] {}\n        inertia: {:?},   // [kg m^2] {}\n        com: ({:?}, {:?}),   // [m] {}\n    ),\n",
                l.length,
                s(&format!("{name}.length")),
                l.mass,
                s(&format!("{name}.mass")),
                l.inertia,
                s(&format!("{name}.inertia")),
                l.com[0],
                l.com[1],
                s(&format!("{name}.com")),
            )
        };
        let f = &b.foot;
        let mut out = format!(
            "// Robot `{}` read from the URDF file `{file}` by `walkspec init --from-urdf`\n\
             // (the mapping rule: docs/method/model.md). Values in the URDF's zero pose, x forward, z up;\n\
             // each link frame at its proximal joint. Edit freely: walkspec reads this file, not the URDF.\n\
             (\n    gravity: {:?},   // [m/s^2] {}\n",
            self.name,
            b.gravity,
            s("gravity")
        );
        out += &link("trunk", &b.trunk);
        out += &link("thigh", &b.thigh);
        out += &link("shin", &b.shin);
        out += &format!(
            "    foot: (\n        mass: {:?},   // [kg] {}\n        inertia: {:?},   // [kg m^2] {}\n        com: ({:?}, {:?}),   // [m] {}\n        ankle_height: {:?},   // [m] {}\n        heel_length: {:?},   // [m] {}\n        toe_length: {:?},   // [m] {}\n    ),\n)\n",
            f.mass,
            s("foot.mass"),
            f.inertia,
            s("foot.inertia"),
            f.com[0],
            f.com[1],
            s("foot.com"),
            f.ankle_height,
            s("foot.ankle_height"),
            f.heel_length,
            s("foot.heel_length"),
            f.toe_length,
            s("foot.toe_length"),
        );
        out +=
            "// Joint limits in the URDF (not read from this file; about +y, the model's sign):\n";
        for (j, (name, l)) in JointName::ALL
            .iter()
            .zip(self.joints.iter().zip(&self.limits))
        {
            out += &format!(
                "//   {:<7} joint `{name}`: position [{}, {}] rad, velocity {} rad/s, effort {} N m\n",
                j.name(),
                l.lower,
                l.upper,
                l.velocity,
                l.effort
            );
        }
        out
    }
}
