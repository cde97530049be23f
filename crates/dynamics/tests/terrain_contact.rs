//! The simulated ground shaped by a walk's terrain: each point meets the plane under its x
//! (depth along that plane's normal, friction along it); without a terrain the ground is
//! its line, unchanged; bad combinations are refused naming the field.

use walkspec_dynamics::{Ground, MAX_TERRAIN_PIECES};
use walkspec_model::{GroundPiece, Terrain};

fn piece(from: f64, height: f64, slope: f64) -> GroundPiece {
    GroundPiece {
        from,
        height,
        slope,
    }
}

#[test]
fn a_point_meets_the_plane_under_it() {
    let a = 10f64.to_radians();
    let terrain = Terrain {
        pieces: vec![piece(0.5, 0.15, 0.0), piece(1.0, 0.15, a)],
    };
    let g = Ground::huang1999().with_terrain(&terrain).unwrap();
    let lvl = Ground::huang1999();
    // Before the first piece: the level ground at z = 0, as the plain ground.
    let (p, v) = ([0.2, -0.001], [0.01, -0.02]);
    assert_eq!(g.contact(p, v), lvl.contact(p, v));
    // On the tread at 0.15 m: the same contact 0.15 m higher.
    let c = g.contact([0.7, 0.149], v);
    let d = lvl.contact([0.7, -0.001], v);
    assert!((c.depth - 0.001).abs() < 1e-15);
    assert!((c.force[1] - d.force[1]).abs() < 1e-9 * d.force[1].abs());
    assert!((c.force[0] - d.force[0]).abs() < 1e-9);
    // Above a tread, below the next one behind it: free.
    assert_eq!(g.contact([0.45, 0.1], v).force, [0.0, 0.0]);
    // On the ramp: depth along its normal, friction along it, as on a ground of that slope
    // through the ramp's start.
    let ramp = Ground {
        height: 0.15 - 1.0 * a.tan(),
        slope: a,
        ..Ground::huang1999()
    };
    for (x, dz) in [(1.2, -0.002), (1.7, -0.0005)] {
        let z = g.height_at(x) + dz;
        let (c, r) = (g.contact([x, z], v), ramp.contact([x, z], v));
        assert!((c.depth - r.depth).abs() < 1e-12, "{x}");
        assert!((c.depth + dz * a.cos()).abs() < 1e-12, "{x}");
        for k in 0..2 {
            assert!((c.force[k] - r.force[k]).abs() < 1e-6 * r.normal, "{x}");
        }
        assert!((g.depth([x, z]) - c.depth).abs() < 1e-15);
        let n = g.normal_at(x);
        assert!((n[0] + a.sin()).abs() < 1e-15 && (n[1] - a.cos()).abs() < 1e-15);
    }
    assert_eq!(g.height_at(0.7), 0.15);
    assert_eq!(g.plane_at(0.2), ([0.0, 0.0], 0.0));
}

#[test]
fn without_a_terrain_the_ground_is_its_line() {
    let g = Ground {
        height: 0.02,
        slope: 0.1,
        ..Ground::huang1999()
    };
    assert_eq!(g.with_terrain(&Terrain::default()).unwrap(), g);
    assert_eq!(g.normal_at(3.0), g.normal_direction());
    assert_eq!(g.height_at(2.0), 0.02 + 2.0 * 0.1_f64.tan());
    assert_eq!(g.plane_at(5.0), ([0.0, 0.02], 0.1));
    // The ground file keeps no terrain: it serializes as before.
    let t = Terrain {
        pieces: vec![piece(0.5, 0.15, 0.0)],
    };
    let g0 = Ground::huang1999();
    let gt = g0.with_terrain(&t).unwrap();
    assert_eq!(gt.to_ron_string(), g0.to_ron_string());
}

#[test]
fn bad_terrains_are_refused_naming_the_field() {
    let t = Terrain {
        pieces: vec![piece(0.5, 0.15, 0.0)],
    };
    let tilted = Ground {
        slope: 0.1,
        ..Ground::huang1999()
    };
    let e = tilted.with_terrain(&t).unwrap_err().to_string();
    assert!(e.contains("`slope` = 0.1") && e.contains("terrain"), "{e}");
    let many = Terrain {
        pieces: (0..=MAX_TERRAIN_PIECES)
            .map(|i| piece(i as f64, 0.0, 0.0))
            .collect(),
    };
    let e = Ground::huang1999()
        .with_terrain(&many)
        .unwrap_err()
        .to_string();
    assert!(e.contains("at most 64"), "{e}");
    let nan = Terrain {
        pieces: vec![piece(0.5, f64::NAN, 0.0)],
    };
    let e = Ground::huang1999()
        .with_terrain(&nan)
        .unwrap_err()
        .to_string();
    assert!(e.contains("`terrain[0].height` = NaN"), "{e}");
}
