//! The ground's shape in the sagittal plane: piecewise planes (lines in x-z), level at z = 0
//! before the first piece, each piece running from its `from` to the next piece's `from`.
//!
//! Where two pieces meet at different heights the ground has a vertical face (a stair
//! riser); its top corner is the *edge* (a stair nose). Where they meet at the same height
//! with different slopes it has a kink (the foot of a ramp), which is an edge too.
//! Slopes are grades: positive rising forward (+x), so a foot flat on a piece of slope
//! `s` [rad] has the pitch `-s` in the project's angle convention (positive toe-down).

use serde::{Deserialize, Serialize};

/// One plane of the ground: from world x `from` [m] (to the next piece's `from`, or
/// forever), height `height` [m] at `from`, slope `slope` [rad] (positive rising forward).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GroundPiece {
    /// [m] World x where this piece starts.
    pub from: f64,
    /// [m] Ground height at `from`.
    pub height: f64,
    /// [rad] Slope (grade angle), positive rising forward.
    pub slope: f64,
}

/// The local ground at one x: a point on it, its slope and its unit normal.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GroundPlane {
    /// [m] A point `(x, z)` on the plane.
    pub point: [f64; 2],
    /// [rad] Slope, positive rising forward.
    pub slope: f64,
}

impl GroundPlane {
    /// Level ground at z = 0.
    pub const LEVEL: GroundPlane = GroundPlane {
        point: [0.0, 0.0],
        slope: 0.0,
    };

    /// [m] Height of the plane at world x `x` [m].
    #[inline]
    pub fn height(&self, x: f64) -> f64 {
        self.point[1] + (x - self.point[0]) * self.slope.tan()
    }

    /// Unit direction `(cos s, sin s)` along the plane (forward).
    #[inline]
    pub fn direction(&self) -> [f64; 2] {
        let (s, c) = self.slope.sin_cos();
        [c, s]
    }

    /// Unit normal `(-sin s, cos s)` out of the ground.
    #[inline]
    pub fn normal(&self) -> [f64; 2] {
        let (s, c) = self.slope.sin_cos();
        [-s, c]
    }

    /// [m] Signed distance of the world point `p = (x, z)` [m] above the plane along its
    /// normal (negative below).
    #[inline]
    pub fn distance(&self, p: [f64; 2]) -> f64 {
        let n = self.normal();
        n[0] * (p[0] - self.point[0]) + n[1] * (p[1] - self.point[1])
    }

    /// Whether `other` is the same plane (slopes and heights equal within `tol` [rad, m]).
    pub fn same_as(&self, other: &GroundPlane, tol: f64) -> bool {
        (self.slope - other.slope).abs() <= tol
            && (self.height(other.point[0]) - other.point[1]).abs() <= tol
    }
}

/// The ground profile: level at z = 0 before `pieces[0].from`, then each piece in turn
/// (`from` strictly increasing; checked by the walk's validation, not here). Empty: level
/// ground everywhere. RON: a list `[(from: 0.165, height: 0.15, slope: 0.0), ...]`.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(transparent)]
pub struct Terrain {
    /// The pieces in increasing `from`.
    pub pieces: Vec<GroundPiece>,
}

impl Terrain {
    /// Whether the ground is level at z = 0 everywhere (no pieces).
    pub fn is_level(&self) -> bool {
        self.pieces.is_empty()
    }

    /// Index of the piece holding world x `x` [m] (the last with `from <= x`); `None` for
    /// the level ground before the first piece.
    #[inline]
    pub fn piece_index(&self, x: f64) -> Option<usize> {
        let n = self.pieces.partition_point(|p| p.from <= x);
        n.checked_sub(1)
    }

    /// The plane of piece `i` (`None`: the level ground before the first piece).
    #[inline]
    pub fn plane(&self, i: Option<usize>) -> GroundPlane {
        match i {
            None => GroundPlane::LEVEL,
            Some(i) => {
                let p = &self.pieces[i];
                GroundPlane {
                    point: [p.from, p.height],
                    slope: p.slope,
                }
            }
        }
    }

    /// The plane under world x `x` [m].
    #[inline]
    pub fn plane_at(&self, x: f64) -> GroundPlane {
        self.plane(self.piece_index(x))
    }

    /// [m] Ground height at world x `x` [m] (at a piece's `from`, that piece's height).
    #[inline]
    pub fn height(&self, x: f64) -> f64 {
        self.plane_at(x).height(x)
    }

    /// [m] The edges `(x, z)`: at each piece's start, the higher of the two pieces' heights
    /// there (a stair nose, or the kink of a ramp), in increasing x.
    pub fn edges(&self) -> impl Iterator<Item = [f64; 2]> + '_ {
        self.pieces.iter().enumerate().map(|(i, p)| {
            let before = self.plane(i.checked_sub(1)).height(p.from);
            [p.from, before.max(p.height)]
        })
    }

    /// [m] The edges `(x, z)` of the risers (the pieces' starts where the height jumps by
    /// more than 1e-9 m, up or down; not the kinks between slopes), in increasing x.
    pub fn risers(&self) -> impl Iterator<Item = [f64; 2]> + '_ {
        self.pieces.iter().enumerate().filter_map(|(i, p)| {
            let before = self.plane(i.checked_sub(1)).height(p.from);
            ((p.height - before).abs() > 1e-9).then_some([p.from, before.max(p.height)])
        })
    }

    /// [m] Highest ground point over world x in `[x0, x1]` [m]: the ends and the edges
    /// between them (the ground is piecewise linear).
    pub fn max_height(&self, x0: f64, x1: f64) -> f64 {
        let mut h = self.height(x0).max(self.height(x1));
        for e in self.edges() {
            if e[0] > x0 && e[0] <= x1 {
                h = h.max(e[1]);
            }
        }
        h
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn stairs() -> Terrain {
        Terrain {
            pieces: vec![
                GroundPiece {
                    from: 0.165,
                    height: 0.15,
                    slope: 0.0,
                },
                GroundPiece {
                    from: 0.465,
                    height: 0.30,
                    slope: 0.0,
                },
            ],
        }
    }

    #[test]
    fn heights_and_edges_of_stairs_and_a_ramp() {
        let t = stairs();
        assert_eq!(t.height(-1.0), 0.0);
        assert_eq!(t.height(0.1649), 0.0);
        assert_eq!(t.height(0.165), 0.15);
        assert_eq!(t.height(0.4), 0.15);
        assert_eq!(t.height(5.0), 0.30);
        let e: Vec<_> = t.edges().collect();
        assert_eq!(e, vec![[0.165, 0.15], [0.465, 0.30]]);
        assert_eq!(t.max_height(0.0, 0.3), 0.15);
        assert_eq!(t.max_height(0.0, 0.1), 0.0);
        let a = 10f64.to_radians();
        let ramp = Terrain {
            pieces: vec![GroundPiece {
                from: 0.5,
                height: 0.0,
                slope: a,
            }],
        };
        assert!((ramp.height(1.5) - a.tan()).abs() < 1e-15);
        assert_eq!(ramp.edges().next(), Some([0.5, 0.0]));
        // Risers: the stairs' edges; a kink is not one, a step down is (its upper corner).
        assert_eq!(t.risers().collect::<Vec<_>>(), e);
        assert_eq!(ramp.risers().next(), None);
        let down = Terrain {
            pieces: vec![GroundPiece {
                from: 0.5,
                height: -0.15,
                slope: 0.0,
            }],
        };
        assert_eq!(down.risers().collect::<Vec<_>>(), vec![[0.5, 0.0]]);
        let p = ramp.plane_at(1.0);
        // A point 0.01 m above the surface along the normal.
        let n = p.normal();
        let s = [1.0, p.height(1.0)];
        let q = [s[0] + 0.01 * n[0], s[1] + 0.01 * n[1]];
        assert!((p.distance(q) - 0.01).abs() < 1e-15);
        assert!(p.same_as(&ramp.plane_at(2.0), 1e-12));
        assert!(!p.same_as(&GroundPlane::LEVEL, 1e-12));
    }

    #[test]
    fn terrain_ron_is_a_plain_list() {
        let t: Terrain = ron::from_str("[(from: 0.165, height: 0.15, slope: 0.0)]").unwrap();
        assert_eq!(t.pieces.len(), 1);
        assert!(ron::from_str::<Terrain>("[(from: 0.1, height: 0.1, slope: 0.0, x: 1)]").is_err());
        assert!(Terrain::default().is_level());
    }
}
