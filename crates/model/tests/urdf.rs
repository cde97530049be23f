//! The URDF reader: the Table 1 fixture is `Biped::huang1999()`, edits to the XML change the
//! description as their numbers say, joint order does not matter, random planar bipeds written
//! to URDF read back, and every error names its link or joint.

use proptest::prelude::*;
use walkspec_model::{Biped, ModelError, biped_from_urdf_str};

const FIXTURE: &str = include_str!("../../../fixtures/robots/biped7.urdf");

fn close(a: &Biped, b: &Biped, tol: f64) -> Result<(), String> {
    let fa = flat(a);
    let fb = flat(b);
    for (k, (x, y)) in fa.iter().zip(&fb).enumerate() {
        if (x - y).abs() > tol * 1f64.max(x.abs()) {
            return Err(format!("field {k}: {x} vs {y}\n{a:?}\n{b:?}"));
        }
    }
    Ok(())
}

fn flat(b: &Biped) -> Vec<f64> {
    let mut v = vec![b.gravity];
    for l in [b.trunk, b.thigh, b.shin] {
        v.extend([l.length, l.mass, l.inertia, l.com[0], l.com[1]]);
    }
    let f = b.foot;
    v.extend([
        f.mass,
        f.inertia,
        f.com[0],
        f.com[1],
        f.ankle_height,
        f.heel_length,
        f.toe_length,
    ]);
    v
}

fn read(text: &str) -> Biped {
    biped_from_urdf_str(text).expect("reads").biped
}

fn message(text: &str) -> String {
    match biped_from_urdf_str(text) {
        Ok(r) => panic!("should fail, read {:?}", r.biped),
        Err(e @ ModelError::Urdf { .. }) => e.to_string(),
        Err(e) => panic!("not a URDF error: {e}"),
    }
}

#[test]
fn the_fixture_is_table_1() {
    let robot = biped_from_urdf_str(FIXTURE).unwrap();
    close(&robot.biped, &Biped::huang1999(), 1e-12).unwrap();
    // Frames without pitch read the file's numbers as they are: bit for bit Table 1.
    assert_eq!(robot.biped, Biped::huang1999());
    assert_eq!(robot.name, "biped7");
    assert_eq!(
        robot.joints,
        [
            "right_hip",
            "right_knee",
            "right_ankle",
            "left_hip",
            "left_knee",
            "left_ankle"
        ]
    );
    for l in robot.limits {
        assert_eq!(
            (l.lower, l.upper, l.velocity, l.effort),
            (-10.0, 10.0, 1e6, 1e6)
        );
    }
    assert!(
        robot
            .source("foot.heel_length")
            .unwrap()
            .contains("right_heel")
    );
    assert!(robot.source("trunk.length").unwrap().contains("twice"));
}

#[test]
fn the_commented_ron_reads_back_to_the_same_robot() {
    let robot = biped_from_urdf_str(FIXTURE).unwrap();
    let ron = robot.to_commented_ron("biped7.urdf");
    assert!(ron.contains("link `right_thigh` <mass>"), "{ron}");
    assert!(ron.contains("knee_r"), "{ron}");
    assert_eq!(Biped::from_ron_str(&ron).unwrap(), robot.biped);
}

#[test]
fn a_heavier_trunk_and_a_longer_shin_change_the_description() {
    let heavier = FIXTURE.replace(r#"<mass value="36.0"/>"#, r#"<mass value="40.5"/>"#);
    let b = read(&heavier);
    let mut want = Biped::huang1999();
    want.trunk.mass = 40.5;
    close(&b, &want, 1e-12).unwrap();

    // Both ankles 5 cm lower: the shin is 0.45 m; its COM stays where the file puts it.
    let longer = FIXTURE.replace(
        "<child link=\"right_foot\"/>\n    <origin xyz=\"0.0 0.0 -0.4\"",
        "<child link=\"right_foot\"/>\n    <origin xyz=\"0.0 0.0 -0.45\"",
    );
    let longer = longer.replace(
        "<child link=\"left_foot\"/>\n    <origin xyz=\"0.0 0.0 -0.4\"",
        "<child link=\"left_foot\"/>\n    <origin xyz=\"0.0 0.0 -0.45\"",
    );
    assert_ne!(longer, FIXTURE);
    let b = read(&longer);
    let mut want = Biped::huang1999();
    want.shin.length = 0.45;
    close(&b, &want, 1e-12).unwrap();
    assert!((b.standing_hip_height() - 0.95).abs() < 1e-12);

    // Only one leg longer: the legs differ, and the message says which.
    let one = FIXTURE.replace(
        "<child link=\"left_foot\"/>\n    <origin xyz=\"0.0 0.0 -0.4\"",
        "<child link=\"left_foot\"/>\n    <origin xyz=\"0.0 0.0 -0.45\"",
    );
    let m = message(&one);
    assert!(m.contains("shin length") && m.contains("left_shin"), "{m}");
}

/// The `<link>` and `<joint>` elements of a document, as text, in order.
fn elements(text: &str) -> (String, Vec<String>) {
    let start = text.find("<robot").unwrap();
    let open_end = start + text[start..].find('>').unwrap() + 1;
    let body_end = text.rfind("</robot>").unwrap();
    let mut out = Vec::new();
    let mut rest = &text[open_end..body_end];
    while let Some(i) = rest.find(['<']) {
        rest = &rest[i..];
        if rest.starts_with("<!--") {
            let e = rest.find("-->").unwrap() + 3;
            rest = &rest[e..];
            continue;
        }
        let tag = if rest.starts_with("<link") {
            "link"
        } else {
            "joint"
        };
        let self_closing = rest[..rest.find('>').unwrap()].ends_with('/');
        let end = if self_closing {
            rest.find('>').unwrap() + 1
        } else {
            let close = format!("</{tag}>");
            rest.find(&close).unwrap() + close.len()
        };
        out.push(rest[..end].to_string());
        rest = &rest[end..];
    }
    (text[..open_end].to_string(), out)
}

#[test]
fn element_order_does_not_matter() {
    let (head, mut parts) = elements(FIXTURE);
    assert_eq!(parts.len(), 27, "14 links and 13 joints in the fixture");
    let want = read(FIXTURE);
    // Reversed, and a fixed pseudo-random shuffle (left leg before right, joints before links).
    parts.reverse();
    let reversed = format!("{head}\n{}\n</robot>\n", parts.join("\n"));
    assert_eq!(read(&reversed), want);
    let mut seed = 12345u64;
    for _ in 0..5 {
        for i in (1..parts.len()).rev() {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            parts.swap(i, (seed >> 33) as usize % (i + 1));
        }
        let shuffled = format!("{head}\n{}\n</robot>\n", parts.join("\n"));
        assert_eq!(read(&shuffled), want);
    }
}

#[test]
fn a_root_trunk_and_named_sides_and_a_collision_box_foot() {
    // The trunk is the root (floating base implied), sides are `r_`/`_l`, the feet have
    // boxes instead of heel and toe frames, the trunk a box giving its length, and the
    // inertials are rotated.
    let text = planar_urdf(&Params::table1(), Style::Compact);
    close(&read(&text), &Biped::huang1999(), 1e-12).unwrap();
}

#[test]
fn a_world_fixed_to_the_trunk_is_a_floating_base() {
    // `world` bolted to the trunk (the root of the compact style) through a fixed joint.
    let text = planar_urdf(&Params::table1(), Style::Compact).replace(
        "<robot name=\"random\">\n",
        "<robot name=\"random\">\n<link name=\"world\"/><joint name=\"bolt\" type=\"fixed\"><parent link=\"world\"/><child link=\"torso\"/></joint>\n",
    );
    assert!(text.contains("bolt"));
    close(&read(&text), &Biped::huang1999(), 1e-12).unwrap();
}

#[test]
fn errors_name_the_link_or_joint() {
    // An axis not along y.
    let m = message(&FIXTURE.replacen(
        "<axis xyz=\"0.0 1.0 0.0\"/>\n    <limit lower=\"-10.0\" upper=\"10.0\" effort=\"1e6\" velocity=\"1e6\"/>\n  </joint>\n  <link name=\"right_shin\">",
        "<axis xyz=\"0.0 1.0 0.1\"/>\n    <limit lower=\"-10.0\" upper=\"10.0\" effort=\"1e6\" velocity=\"1e6\"/>\n  </joint>\n  <link name=\"right_shin\">",
        1,
    ));
    assert!(
        m.contains("not planar") && m.contains("`right_knee`"),
        "{m}"
    );
    // An offset out of the plane (the knee 1 mm to the side).
    let m = message(&FIXTURE.replace(
        "<child link=\"left_shin\"/>\n    <origin xyz=\"0.0 0.0 -0.4\"",
        "<child link=\"left_shin\"/>\n    <origin xyz=\"0.0 0.001 -0.4\"",
    ));
    assert!(
        m.contains("not planar") && m.contains("`left_knee`") && m.contains("0.001"),
        "{m}"
    );
    // A centre of mass out of the plane.
    let m = message(&FIXTURE.replace(
        "<origin xyz=\"0.015 0.0 -0.05\"",
        "<origin xyz=\"0.015 0.02 -0.05\"",
    ));
    assert!(m.contains("not planar") && m.contains("right_foot"), "{m}");
    // A roll in an origin.
    let m = message(&FIXTURE.replacen("rpy=\"0 0 0\"/>\n    <axis xyz=\"0.0 1.0 0.0\"/>\n    <limit lower=\"-10.0\" upper=\"10.0\" effort=\"1e6\" velocity=\"1e6\"/>\n  </joint>\n  <link name=\"right_thigh\">", "rpy=\"0.1 0 0\"/>\n    <axis xyz=\"0.0 1.0 0.0\"/>\n    <limit lower=\"-10.0\" upper=\"10.0\" effort=\"1e6\" velocity=\"1e6\"/>\n  </joint>\n  <link name=\"right_thigh\">", 1));
    assert!(
        m.contains("not planar") && m.contains("`right_hip`") && m.contains("roll"),
        "{m}"
    );
    // Wrong topology: the right leg has no ankle joint (the foot is fixed to the shin).
    let m = message(&FIXTURE.replace(
        "<joint name=\"right_ankle\" type=\"revolute\">",
        "<joint name=\"right_ankle\" type=\"fixed\">",
    ));
    assert!(
        m.contains("wrong topology") && m.contains("`right_shin`") && m.contains("0 movable"),
        "{m}"
    );
    // Wrong topology: a third leg.
    let extra = FIXTURE.replace(
        "</robot>",
        "<link name=\"tail\"><inertial><mass value=\"1\"/><inertia ixx=\"1\" ixy=\"0\" ixz=\"0\" iyy=\"1\" iyz=\"0\" izz=\"1\"/></inertial></link>\n<joint name=\"tail_joint\" type=\"revolute\"><parent link=\"trunk\"/><child link=\"tail\"/><axis xyz=\"0 1 0\"/></joint>\n</robot>",
    );
    let m = message(&extra);
    assert!(
        m.contains("wrong topology")
            && m.contains("`trunk`")
            && m.contains("3 movable")
            && m.contains("tail_joint"),
        "{m}"
    );
    // Wrong topology: a prismatic knee.
    let m = message(&FIXTURE.replace(
        "<joint name=\"left_knee\" type=\"revolute\">",
        "<joint name=\"left_knee\" type=\"prismatic\">",
    ));
    assert!(m.contains("`left_knee`") && m.contains("prismatic"), "{m}");
    // Wrong topology: two roots.
    let m = message(&FIXTURE.replace(
        "<link name=\"world\"/>",
        "<link name=\"world\"/><link name=\"stray\"/>",
    ));
    assert!(m.contains("2 root links") && m.contains("`stray`"), "{m}");
    // A missing inertial.
    let no_inertial = FIXTURE.replacen(
        "<link name=\"left_shin\">\n    <inertial>\n      <origin xyz=\"0.0 0.0 -0.2\" rpy=\"0 0 0\"/>\n      <mass value=\"3.7\"/>\n      <inertia ixx=\"0.08\" ixy=\"0\" ixz=\"0\" iyy=\"0.08\" iyz=\"0\" izz=\"0.08\"/>\n    </inertial>\n  </link>",
        "<link name=\"left_shin\"/>",
        1,
    );
    assert_ne!(no_inertial, FIXTURE);
    let m = message(&no_inertial);
    assert!(
        m.contains("missing inertial") && m.contains("`left_shin`"),
        "{m}"
    );
    // A mesh-only foot with no heel and toe frames.
    let mesh = FIXTURE
        .replace("right_heel", "right_marker_a")
        .replace("right_toe", "right_marker_b")
        .replace(
            "<link name=\"right_foot\">",
            "<link name=\"right_foot\">\n    <collision><geometry><mesh filename=\"foot.stl\"/></geometry></collision>",
        );
    let m = message(&mesh);
    assert!(
        m.contains("`right_foot`") && m.contains("mesh") && m.contains("heel and toe"),
        "{m}"
    );
    // Sides that cannot be told apart.
    let m = message(
        &FIXTURE
            .replace("left_hip", "other_hip")
            .replace("left_thigh", "other_thigh"),
    );
    assert!(
        m.contains("right from left") && m.contains("`other_hip`"),
        "{m}"
    );
    // A bent knee in the zero pose.
    let m = message(&FIXTURE.replace(
        "<child link=\"right_shin\"/>\n    <origin xyz=\"0.0 0.0 -0.4\"",
        "<child link=\"right_shin\"/>\n    <origin xyz=\"0.05 0.0 -0.4\"",
    ));
    assert!(
        m.contains("`right_knee`") && m.contains("straight below"),
        "{m}"
    );
    // Not XML at all.
    let m = message("<robot><link name=\"a\"></robot>");
    assert!(m.contains("not XML"), "{m}");
}

/// A planar biped's numbers, as the test's writer takes them.
#[derive(Debug, Clone)]
struct Params {
    biped: Biped,
    /// [rad] Pitch of each inertial frame (the writer rotates the tensor to match).
    tilt: [f64; 4],
    /// [m] Lateral offset of the hips.
    hip_y: f64,
}

impl Params {
    fn table1() -> Params {
        Params {
            biped: Biped::huang1999(),
            tilt: [0.3, -0.2, 0.1, 0.7],
            hip_y: 0.09,
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Style {
    /// A world-rooted prismatic/prismatic/revolute base, heel and toe frames, sides `right`/`left`.
    Fixture,
    /// The trunk as the root, sides `r_`/`_l`, collision boxes for feet and trunk.
    Compact,
}

/// An inertial of mass `m`, pitch inertia `iyy` about the COM `(x, z)`, written in a frame
/// pitched by `tilt` (so the file's iyy is the same, the others mixed).
fn inertial(m: f64, iyy: f64, com: [f64; 2], tilt: f64) -> String {
    // Principal moments (ixx_p, iyy, izz_p) in a frame pitched by tilt about y: the file's
    // tensor is the principal one; rotating it by R_y(tilt) into the link frame mixes ixx and
    // izz only, so (R I R^T)_yy = iyy.
    let (ixx, izz) = (iyy * 0.9, iyy * 1.1);
    format!(
        "<inertial><origin xyz=\"{:?} 0 {:?}\" rpy=\"0 {tilt:?} 0\"/><mass value=\"{m:?}\"/><inertia ixx=\"{ixx:?}\" ixy=\"0\" ixz=\"0.001\" iyy=\"{iyy:?}\" iyz=\"0\" izz=\"{izz:?}\"/></inertial>",
        com[0], com[1]
    )
}

fn joint(name: &str, kind: &str, parent: &str, child: &str, xyz: [f64; 3], axis: &str) -> String {
    format!(
        "<joint name=\"{name}\" type=\"{kind}\"><parent link=\"{parent}\"/><child link=\"{child}\"/><origin xyz=\"{:?} {:?} {:?}\" rpy=\"0 0 0\"/><axis xyz=\"{axis}\"/><limit lower=\"-2\" upper=\"2\" effort=\"300\" velocity=\"8\"/></joint>",
        xyz[0], xyz[1], xyz[2]
    )
}

/// The small URDF writer of the tests.
fn planar_urdf(p: &Params, style: Style) -> String {
    let b = &p.biped;
    let mut parts = Vec::new();
    let (trunk, sides): (&str, [(&str, &str, f64); 2]) = match style {
        Style::Fixture => ("trunk", [("right_", "", -p.hip_y), ("left_", "", p.hip_y)]),
        Style::Compact => ("torso", [("r_", "", -p.hip_y), ("", "_l", p.hip_y)]),
    };
    if style == Style::Fixture {
        parts.push("<link name=\"world\"/><link name=\"bx\"/><link name=\"bz\"/>".to_string());
        parts.push(joint(
            "base_x",
            "prismatic",
            "world",
            "bx",
            [0.0; 3],
            "1 0 0",
        ));
        parts.push(joint("base_z", "prismatic", "bx", "bz", [0.0; 3], "0 0 1"));
        parts.push(joint(
            "base_pitch",
            "revolute",
            "bz",
            trunk,
            [0.0; 3],
            "0 1 0",
        ));
    }
    let collision = |xyz: [f64; 2], size: [f64; 2]| {
        format!(
            "<collision><origin xyz=\"{:?} 0 {:?}\"/><geometry><box size=\"{:?} 0.1 {:?}\"/></geometry></collision>",
            xyz[0], xyz[1], size[0], size[1]
        )
    };
    let t = &b.trunk;
    let trunk_box = if style == Style::Compact {
        collision([0.0, t.length / 2.0], [0.2, t.length])
    } else {
        String::new()
    };
    parts.push(format!(
        "<link name=\"{trunk}\">{}{trunk_box}</link>",
        inertial(t.mass, t.inertia, t.com, p.tilt[0])
    ));
    let f = &b.foot;
    for (pre, post, y) in sides {
        let n = |s: &str| format!("{pre}{s}{post}");
        parts.push(joint(
            &n("hip"),
            "revolute",
            trunk,
            &n("thigh"),
            [0.0, y, 0.0],
            "0 1 0",
        ));
        parts.push(format!(
            "<link name=\"{}\">{}</link>",
            n("thigh"),
            inertial(b.thigh.mass, b.thigh.inertia, b.thigh.com, p.tilt[1])
        ));
        parts.push(joint(
            &n("knee"),
            "revolute",
            &n("thigh"),
            &n("shin"),
            [0.0, 0.0, -b.thigh.length],
            "0 1 0",
        ));
        parts.push(format!(
            "<link name=\"{}\">{}</link>",
            n("shin"),
            inertial(b.shin.mass, b.shin.inertia, b.shin.com, p.tilt[2])
        ));
        parts.push(joint(
            &n("ankle"),
            "continuous",
            &n("shin"),
            &n("foot"),
            [0.0, 0.0, -b.shin.length],
            "0 1 0",
        ));
        let sole = if style == Style::Compact {
            let len = f.heel_length + f.toe_length;
            collision(
                [(f.toe_length - f.heel_length) / 2.0, -f.ankle_height / 2.0],
                [len, f.ankle_height],
            )
        } else {
            String::new()
        };
        parts.push(format!(
            "<link name=\"{}\">{}{sole}</link>",
            n("foot"),
            inertial(f.mass, f.inertia, f.com, p.tilt[3])
        ));
        if style == Style::Fixture {
            parts.push(format!(
                "<link name=\"{}\"/><link name=\"{}\"/>",
                n("heel"),
                n("toe")
            ));
            parts.push(format!("<joint name=\"{}\" type=\"fixed\"><parent link=\"{}\"/><child link=\"{}\"/><origin xyz=\"{:?} 0 {:?}\"/></joint>", n("heel_fixed"), n("foot"), n("heel"), -f.heel_length, -f.ankle_height));
            parts.push(format!("<joint name=\"{}\" type=\"fixed\"><parent link=\"{}\"/><child link=\"{}\"/><origin xyz=\"{:?} 0 {:?}\"/></joint>", n("toe_fixed"), n("foot"), n("toe"), f.toe_length, -f.ankle_height));
        }
    }
    format!(
        "<?xml version=\"1.0\"?>\n<robot name=\"random\">\n{}\n</robot>\n",
        parts.join("\n")
    )
}

fn arb_link(length: (f64, f64)) -> impl Strategy<Value = walkspec_model::Link> {
    (
        length.0..length.1,
        0.5f64..50.0,
        0.005f64..1.0,
        -0.05f64..0.05,
        0.1f64..0.9,
    )
        .prop_map(|(length, mass, inertia, cx, cz)| walkspec_model::Link {
            length,
            mass,
            inertia,
            com: [cx, -cz * length],
        })
}

fn arb_params() -> impl Strategy<Value = Params> {
    (
        arb_link((0.2, 1.0)),
        arb_link((0.15, 0.6)),
        arb_link((0.15, 0.6)),
        (0.2f64..5.0, 0.001f64..0.05, -0.05f64..0.05, -0.08f64..-0.01),
        (0.03f64..0.15, 0.03f64..0.15, 0.05f64..0.25),
        proptest::array::uniform4(-1.5f64..1.5),
        0.0f64..0.2,
    )
        .prop_map(
            |(mut trunk, thigh, shin, (fm, fi, fx, fz), (an, heel, toe), tilt, hip_y)| {
                trunk.com[1] = -trunk.com[1];
                Params {
                    biped: Biped {
                        gravity: 9.81,
                        trunk,
                        thigh,
                        shin,
                        foot: walkspec_model::Foot {
                            mass: fm,
                            inertia: fi,
                            com: [fx, fz],
                            ankle_height: an,
                            heel_length: heel,
                            toe_length: toe,
                        },
                    },
                    tilt,
                    hip_y,
                }
            },
        )
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(128))]
    #[test]
    fn random_planar_bipeds_read_back(p in arb_params()) {
        // The fixture style: no trunk box, so the trunk length is twice the COM height.
        let text = planar_urdf(&p, Style::Fixture);
        let mut want = p.biped;
        want.trunk.length = 2.0 * want.trunk.com[1];
        close(&read(&text), &want, 1e-12).map_err(TestCaseError::fail)?;
        // The compact style: trunk and sole from their boxes.
        let text = planar_urdf(&p, Style::Compact);
        close(&read(&text), &p.biped, 1e-12).map_err(TestCaseError::fail)?;
    }
}

#[test]
fn limits_follow_the_axis_sign_and_the_joint_type() {
    // The right knee about -y with limits [-0.1, 2.5]: in the model's sign, [-2.5, 0.1].
    let flipped = FIXTURE.replacen(
        "<axis xyz=\"0.0 1.0 0.0\"/>\n    <limit lower=\"-10.0\" upper=\"10.0\" effort=\"1e6\" velocity=\"1e6\"/>\n  </joint>\n  <link name=\"right_shin\">",
        "<axis xyz=\"0.0 -1.0 0.0\"/>\n    <limit lower=\"-0.1\" upper=\"2.5\" effort=\"150\" velocity=\"6\"/>\n  </joint>\n  <link name=\"right_shin\">",
        1,
    );
    assert_ne!(flipped, FIXTURE);
    let r = biped_from_urdf_str(&flipped).unwrap();
    assert_eq!(r.biped, Biped::huang1999());
    let k = r.limits[walkspec_model::JointName::KneeR.index()];
    assert_eq!(
        (k.lower, k.upper, k.velocity, k.effort),
        (-2.5, 0.1, 6.0, 150.0)
    );
    // A continuous left ankle has no position limit.
    let continuous = FIXTURE.replace(
        "<joint name=\"left_ankle\" type=\"revolute\">",
        "<joint name=\"left_ankle\" type=\"continuous\">",
    );
    let a = biped_from_urdf_str(&continuous).unwrap().limits[5];
    assert_eq!((a.lower, a.upper), (f64::NEG_INFINITY, f64::INFINITY));
}
