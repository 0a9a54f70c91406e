//! The model: beams made of property segments, and the point elements that couple them.

use crate::error::{FeError, Item};

/// Boundary condition at one end of a beam.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum FeBoundary {
    /// No constraint (`M = Q = 0` is natural).
    #[default]
    Free,
    /// `Y = 0` (and `M = 0` natural).
    Pinned,
    /// `Y = Θ = 0`.
    Clamped,
    /// `Θ = 0` (and `Q = 0` natural).
    Sliding,
}

impl FeBoundary {
    /// Whether the deflection `Y` is prescribed to zero.
    pub fn fixes_deflection(self) -> bool {
        matches!(self, FeBoundary::Pinned | FeBoundary::Clamped)
    }

    /// Whether the rotation `Θ` is prescribed to zero.
    pub fn fixes_rotation(self) -> bool {
        matches!(self, FeBoundary::Clamped | FeBoundary::Sliding)
    }
}

/// A piece of beam with constant properties.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FeSegment {
    /// Length `l` (m), > 0.
    pub length: f64,
    /// Bending stiffness `EI` (N·m²), > 0.
    pub ei: f64,
    /// Mass per unit length `m̄` (kg/m), ≥ 0. Zero is accepted but makes the mass matrix
    /// singular unless lumped masses cover every node of the segment.
    pub mass_per_length: f64,
    /// Constant axial force `S` (N), tension positive.
    pub axial_force: f64,
    /// Shear stiffness `κGA` (N), > 0; `+∞` (the default) for no shear deformation. A finite
    /// value makes the segment's elements Timoshenko elements.
    pub shear_stiffness: f64,
    /// Rotary inertia per unit length `ρI` (kg·m), ≥ 0 (default 0).
    pub rotary_inertia: f64,
}

impl FeSegment {
    /// A segment with the given length, `EI`, `m̄` and axial force `S` (tension positive).
    pub fn new(length: f64, ei: f64, mass_per_length: f64, axial_force: f64) -> Self {
        FeSegment {
            length,
            ei,
            mass_per_length,
            axial_force,
            shear_stiffness: f64::INFINITY,
            rotary_inertia: 0.0,
        }
    }

    /// The same segment as a Timoshenko beam with shear stiffness `κGA` (N, `+∞` for none) and
    /// rotary inertia `ρI` (kg·m). Its elements interpolate the deflection and the section
    /// rotation with the interdependent cubic and quadratic functions that are exact for the
    /// static Timoshenko beam (no shear locking), with consistent mass.
    pub fn with_timoshenko(self, shear_stiffness: f64, rotary_inertia: f64) -> Self {
        FeSegment {
            shear_stiffness,
            rotary_inertia,
            ..self
        }
    }
}

/// How the axial forces of a beam act on its bending: which boundary terms the weak form keeps.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum FeAxialModel {
    /// `Q = EI·Y'''` continuous (the seed's convention): the consistent geometric stiffness plus
    /// the non-symmetric end terms `K[v(x_{k−1}), θ(x_{k−1})] += S_k`, `K[v(x_k), θ(x_k)] −= S_k`
    /// of every segment `k`.
    #[default]
    Seed,
    /// Every axial force a dead load (`V = EI·Y''' − S·Y'` continuous): the consistent,
    /// symmetric geometric stiffness only.
    Dead,
    /// Dead axial forces plus a follower point force `T` at the start (the thrust of an
    /// accelerating vehicle, [`FeBeam::follower_thrust`]): one non-symmetric entry
    /// `K[v(0), θ(0)] −= T`.
    Inertial,
}

/// A beam along its own axis `x ∈ [0, L]`, from its start to its end.
#[derive(Debug, Clone, PartialEq)]
pub struct FeBeam {
    /// Name used in error messages.
    pub name: String,
    /// Boundary condition at `x = 0`.
    pub start: FeBoundary,
    /// Boundary condition at `x = L`.
    pub end: FeBoundary,
    /// Property segments, in order from the start; `L` is the sum of their lengths.
    pub segments: Vec<FeSegment>,
    /// Which boundary terms of the axial forces are kept (default: the seed's).
    pub axial_model: FeAxialModel,
    /// The follower force at the start (N, compressive positive), used by
    /// [`FeAxialModel::Inertial`] only.
    pub follower_thrust: f64,
}

impl FeBeam {
    /// A beam made of the given segments.
    pub fn new(name: impl Into<String>, start: FeBoundary, end: FeBoundary, segments: Vec<FeSegment>) -> Self {
        FeBeam {
            name: name.into(),
            start,
            end,
            segments,
            axial_model: FeAxialModel::Seed,
            follower_thrust: 0.0,
        }
    }

    /// The same beam under `axial_model`, with the follower force `follower_thrust` at its start
    /// (N, compressive positive; only [`FeAxialModel::Inertial`] uses it).
    pub fn with_axial_model(mut self, axial_model: FeAxialModel, follower_thrust: f64) -> Self {
        self.axial_model = axial_model;
        self.follower_thrust = follower_thrust;
        self
    }

    /// A uniform beam: one segment of length `length`.
    pub fn uniform(
        name: impl Into<String>,
        start: FeBoundary,
        end: FeBoundary,
        length: f64,
        ei: f64,
        mass_per_length: f64,
        axial_force: f64,
    ) -> Self {
        FeBeam::new(
            name,
            start,
            end,
            vec![FeSegment::new(length, ei, mass_per_length, axial_force)],
        )
    }

    /// Total length `L`, the sum of the segment lengths.
    pub fn length(&self) -> f64 {
        self.segments.iter().map(|s| s.length).sum()
    }
}

/// A point on a beam: beam index in [`FeModel::beams`] and coordinate `x` from its start.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FePoint {
    /// Index of the beam in [`FeModel::beams`].
    pub beam: usize,
    /// Coordinate along the beam, `0 ≤ x ≤ L`.
    pub x: f64,
}

impl FePoint {
    /// The point at `x` on beam `beam`.
    pub fn new(beam: usize, x: f64) -> Self {
        FePoint { beam, x }
    }
}

impl From<(usize, f64)> for FePoint {
    fn from((beam, x): (usize, f64)) -> Self {
        FePoint { beam, x }
    }
}

/// A massless translational spring between two beam points (transverse deflections).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FeSpring {
    /// First end.
    pub a: FePoint,
    /// Second end.
    pub b: FePoint,
    /// Stiffness `K` (N/m), ≥ 0.
    pub stiffness: f64,
    /// Arm of end `a` (m): the end is a point of a rigid body mounted at `a`, at this axial
    /// distance from it, and moves by `v + arm·θ` of the node (0: the node itself).
    pub arm_a: f64,
    /// Arm of end `b` (m).
    pub arm_b: f64,
    /// Loss factor `η` (≥ 0, default 0): the stiffness is the hysteretic `K·(1 + iη)`. Only
    /// the damped solver ([`damped_frequencies`](crate::damped_frequencies)) sees it.
    pub loss_factor: f64,
}

impl FeSpring {
    /// The same spring with the loss factor `η` (its stiffness becomes `K·(1 + iη)`).
    pub fn with_loss_factor(self, loss_factor: f64) -> Self {
        FeSpring { loss_factor, ..self }
    }
}

/// A translational spring from a beam point to the ground.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FeGroundSpring {
    /// Attachment point.
    pub at: FePoint,
    /// Stiffness `K` (N/m), ≥ 0.
    pub stiffness: f64,
    /// Arm (m): the spring stretches by `v + arm·θ` of the node.
    pub arm: f64,
    /// Loss factor `η` (≥ 0, default 0): the stiffness is the hysteretic `K·(1 + iη)`. Only
    /// the damped solver ([`damped_frequencies`](crate::damped_frequencies)) sees it.
    pub loss_factor: f64,
}

impl FeGroundSpring {
    /// The same spring with the loss factor `η` (its stiffness becomes `K·(1 + iη)`).
    pub fn with_loss_factor(self, loss_factor: f64) -> Self {
        FeGroundSpring { loss_factor, ..self }
    }
}

/// A massless viscous dashpot between two beam points: the force `c·(v̇_a − v̇_b)` on the
/// transverse velocities of its ends, which move like the ends of an [`FeSpring`] (`v + arm·θ`).
/// Only the damped solver ([`damped_frequencies`](crate::damped_frequencies)) sees it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FeDashpot {
    /// First end.
    pub a: FePoint,
    /// Second end.
    pub b: FePoint,
    /// Viscous coefficient `c` (N·s/m), ≥ 0.
    pub coefficient: f64,
    /// Arm of end `a` (m), as [`FeSpring::arm_a`].
    pub arm_a: f64,
    /// Arm of end `b` (m).
    pub arm_b: f64,
}

/// A viscous dashpot from a beam point to the ground: the force `c·(v̇ + arm·θ̇)`.
/// Only the damped solver ([`damped_frequencies`](crate::damped_frequencies)) sees it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FeGroundDashpot {
    /// Attachment point.
    pub at: FePoint,
    /// Viscous coefficient `c` (N·s/m), ≥ 0.
    pub coefficient: f64,
    /// Arm (m), as [`FeGroundSpring::arm`].
    pub arm: f64,
}

/// A rotational spring from a beam point to the ground.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FeRotationalSpring {
    /// Attachment point.
    pub at: FePoint,
    /// Stiffness `k` (N·m/rad), ≥ 0.
    pub stiffness: f64,
}

/// A lumped mass with rotary inertia at a beam point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FeMass {
    /// Attachment point.
    pub at: FePoint,
    /// Mass `m` (kg), ≥ 0, acting on the deflection.
    pub mass: f64,
    /// Rotary inertia `J` (kg·m²), ≥ 0, about the centre of mass, acting on the rotation.
    pub rotary_inertia: f64,
    /// Axial offset `c` (m) of the centre of mass from the node (a rigid body mounted there):
    /// the mass moves by `v + c·θ`, a 2×2 block `[[m, m·c], [m·c, J + m·c²]]` on `(v, θ)`.
    pub offset: f64,
}

/// A structure of beams coupled by springs, with ground springs and lumped masses.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct FeModel {
    /// The beams.
    pub beams: Vec<FeBeam>,
    /// Springs between two beam points.
    pub springs: Vec<FeSpring>,
    /// Translational springs to the ground.
    pub ground_springs: Vec<FeGroundSpring>,
    /// Rotational springs to the ground.
    pub rotational_ground_springs: Vec<FeRotationalSpring>,
    /// Lumped masses with rotary inertia.
    pub masses: Vec<FeMass>,
    /// Viscous dashpots between two beam points (damped solver only).
    pub dashpots: Vec<FeDashpot>,
    /// Viscous dashpots to the ground (damped solver only).
    pub ground_dashpots: Vec<FeGroundDashpot>,
}

impl FeModel {
    /// An empty model.
    pub fn new() -> Self {
        FeModel::default()
    }

    /// Adds a beam and returns its index.
    pub fn add_beam(&mut self, beam: FeBeam) -> usize {
        self.beams.push(beam);
        self.beams.len() - 1
    }

    /// Adds a spring of stiffness `stiffness` between points `a` and `b`.
    pub fn add_spring(&mut self, a: impl Into<FePoint>, b: impl Into<FePoint>, stiffness: f64) -> &mut Self {
        self.add_spring_with_arms(a, 0.0, b, 0.0, stiffness)
    }

    /// Adds a spring of stiffness `stiffness` between the points at arms `arm_a` from `a` and
    /// `arm_b` from `b` of rigid bodies mounted there (see [`FeSpring::arm_a`]).
    pub fn add_spring_with_arms(
        &mut self,
        a: impl Into<FePoint>,
        arm_a: f64,
        b: impl Into<FePoint>,
        arm_b: f64,
        stiffness: f64,
    ) -> &mut Self {
        self.springs.push(FeSpring {
            a: a.into(),
            b: b.into(),
            stiffness,
            arm_a,
            arm_b,
            loss_factor: 0.0,
        });
        self
    }

    /// Adds a spring of stiffness `stiffness·(1 + i·loss_factor)` between the points at arms
    /// `arm_a` from `a` and `arm_b` from `b` (see [`FeModel::add_spring_with_arms`]).
    pub fn add_spring_with_loss(
        &mut self,
        a: impl Into<FePoint>,
        arm_a: f64,
        b: impl Into<FePoint>,
        arm_b: f64,
        stiffness: f64,
        loss_factor: f64,
    ) -> &mut Self {
        self.springs.push(FeSpring {
            a: a.into(),
            b: b.into(),
            stiffness,
            arm_a,
            arm_b,
            loss_factor,
        });
        self
    }

    /// Adds a translational spring to the ground at `at`.
    pub fn add_ground_spring(&mut self, at: impl Into<FePoint>, stiffness: f64) -> &mut Self {
        self.add_ground_spring_with_arm(at, 0.0, stiffness)
    }

    /// Adds a translational spring to the ground at the arm `arm` from `at` of a rigid body
    /// mounted there.
    pub fn add_ground_spring_with_arm(&mut self, at: impl Into<FePoint>, arm: f64, stiffness: f64) -> &mut Self {
        self.ground_springs.push(FeGroundSpring {
            at: at.into(),
            stiffness,
            arm,
            loss_factor: 0.0,
        });
        self
    }

    /// Adds a translational spring of stiffness `stiffness·(1 + i·loss_factor)` to the ground at
    /// the arm `arm` from `at` (see [`FeModel::add_ground_spring_with_arm`]).
    pub fn add_ground_spring_with_loss(
        &mut self,
        at: impl Into<FePoint>,
        arm: f64,
        stiffness: f64,
        loss_factor: f64,
    ) -> &mut Self {
        self.ground_springs.push(FeGroundSpring {
            at: at.into(),
            stiffness,
            arm,
            loss_factor,
        });
        self
    }

    /// Adds a viscous dashpot of coefficient `coefficient` (N·s/m) between points `a` and `b`.
    pub fn add_dashpot(&mut self, a: impl Into<FePoint>, b: impl Into<FePoint>, coefficient: f64) -> &mut Self {
        self.add_dashpot_with_arms(a, 0.0, b, 0.0, coefficient)
    }

    /// Adds a viscous dashpot between the points at arms `arm_a` from `a` and `arm_b` from `b`
    /// of rigid bodies mounted there (see [`FeSpring::arm_a`]).
    pub fn add_dashpot_with_arms(
        &mut self,
        a: impl Into<FePoint>,
        arm_a: f64,
        b: impl Into<FePoint>,
        arm_b: f64,
        coefficient: f64,
    ) -> &mut Self {
        self.dashpots.push(FeDashpot {
            a: a.into(),
            b: b.into(),
            coefficient,
            arm_a,
            arm_b,
        });
        self
    }

    /// Adds a viscous dashpot of coefficient `coefficient` (N·s/m) from `at` to the ground.
    pub fn add_ground_dashpot(&mut self, at: impl Into<FePoint>, coefficient: f64) -> &mut Self {
        self.add_ground_dashpot_with_arm(at, 0.0, coefficient)
    }

    /// Adds a viscous dashpot to the ground at the arm `arm` from `at` of a rigid body mounted
    /// there.
    pub fn add_ground_dashpot_with_arm(&mut self, at: impl Into<FePoint>, arm: f64, coefficient: f64) -> &mut Self {
        self.ground_dashpots.push(FeGroundDashpot {
            at: at.into(),
            coefficient,
            arm,
        });
        self
    }

    /// Whether the model has a dashpot or a spring with a non-zero loss factor (which only the
    /// damped solver sees).
    pub fn is_damped(&self) -> bool {
        !self.dashpots.is_empty()
            || !self.ground_dashpots.is_empty()
            || self.springs.iter().any(|s| s.loss_factor != 0.0)
            || self.ground_springs.iter().any(|s| s.loss_factor != 0.0)
    }

    /// Adds a rotational spring to the ground at `at`.
    pub fn add_rotational_ground_spring(&mut self, at: impl Into<FePoint>, stiffness: f64) -> &mut Self {
        self.rotational_ground_springs.push(FeRotationalSpring {
            at: at.into(),
            stiffness,
        });
        self
    }

    /// Adds a lumped mass `mass` with rotary inertia `rotary_inertia` at `at`.
    pub fn add_mass(&mut self, at: impl Into<FePoint>, mass: f64, rotary_inertia: f64) -> &mut Self {
        self.add_offset_mass(at, 0.0, mass, rotary_inertia)
    }

    /// Adds a rigid body mounted at `at` with its centre of mass at the axial `offset` from it:
    /// mass `mass`, rotary inertia `rotary_inertia` about the centre of mass.
    pub fn add_offset_mass(
        &mut self,
        at: impl Into<FePoint>,
        offset: f64,
        mass: f64,
        rotary_inertia: f64,
    ) -> &mut Self {
        self.masses.push(FeMass {
            at: at.into(),
            mass,
            rotary_inertia,
            offset,
        });
        self
    }

    /// Every attachment point with the item it belongs to.
    pub(crate) fn attachment_points(&self) -> Vec<(Item, FePoint)> {
        let mut out = Vec::new();
        for (i, s) in self.springs.iter().enumerate() {
            out.push((Item::Spring(i), s.a));
            out.push((Item::Spring(i), s.b));
        }
        for (i, s) in self.ground_springs.iter().enumerate() {
            out.push((Item::GroundSpring(i), s.at));
        }
        for (i, s) in self.rotational_ground_springs.iter().enumerate() {
            out.push((Item::RotationalGroundSpring(i), s.at));
        }
        for (i, m) in self.masses.iter().enumerate() {
            out.push((Item::Mass(i), m.at));
        }
        for (i, d) in self.dashpots.iter().enumerate() {
            out.push((Item::Dashpot(i), d.a));
            out.push((Item::Dashpot(i), d.b));
        }
        for (i, d) in self.ground_dashpots.iter().enumerate() {
            out.push((Item::GroundDashpot(i), d.at));
        }
        out
    }

    /// Checks every parameter; the first problem found is returned.
    pub fn validate(&self) -> Result<(), FeError> {
        if self.beams.is_empty() {
            return Err(FeError::NoBeams);
        }
        for (b, beam) in self.beams.iter().enumerate() {
            if beam.segments.is_empty() {
                return Err(FeError::NoSegments {
                    beam: b,
                    name: beam.name.clone(),
                });
            }
            for (k, s) in beam.segments.iter().enumerate() {
                let bad = |parameter: &'static str, requirement: &'static str, value: f64| FeError::InvalidSegment {
                    beam: b,
                    name: beam.name.clone(),
                    segment: k,
                    parameter,
                    requirement,
                    value,
                };
                if !(s.length.is_finite() && s.length > 0.0) {
                    return Err(bad("length", "must be finite and > 0", s.length));
                }
                if !(s.ei.is_finite() && s.ei > 0.0) {
                    return Err(bad("ei", "must be finite and > 0", s.ei));
                }
                if !(s.mass_per_length.is_finite() && s.mass_per_length >= 0.0) {
                    return Err(bad("mass_per_length", "must be finite and >= 0", s.mass_per_length));
                }
                if !s.axial_force.is_finite() {
                    return Err(bad("axial_force", "must be finite", s.axial_force));
                }
                if s.shear_stiffness.is_nan() || s.shear_stiffness <= 0.0 || s.shear_stiffness + s.axial_force <= 0.0 {
                    return Err(bad(
                        "shear_stiffness",
                        "must be > 0 and exceed the compression",
                        s.shear_stiffness,
                    ));
                }
                if !(s.rotary_inertia.is_finite() && s.rotary_inertia >= 0.0) {
                    return Err(bad("rotary_inertia", "must be finite and >= 0", s.rotary_inertia));
                }
            }
            if !beam.follower_thrust.is_finite() {
                return Err(FeError::InvalidFollower {
                    beam: b,
                    name: beam.name.clone(),
                    value: beam.follower_thrust,
                });
            }
        }
        let check = |item: Item, parameter: &'static str, value: f64| {
            if value.is_finite() && value >= 0.0 {
                Ok(())
            } else {
                Err(FeError::InvalidParameter { item, parameter, value })
            }
        };
        let finite = |item: Item, parameter: &'static str, value: f64| {
            if value.is_finite() {
                Ok(())
            } else {
                Err(FeError::InvalidParameter { item, parameter, value })
            }
        };
        for (i, s) in self.springs.iter().enumerate() {
            check(Item::Spring(i), "stiffness", s.stiffness)?;
            finite(Item::Spring(i), "arm_a", s.arm_a)?;
            finite(Item::Spring(i), "arm_b", s.arm_b)?;
            check(Item::Spring(i), "loss_factor", s.loss_factor)?;
        }
        for (i, s) in self.ground_springs.iter().enumerate() {
            check(Item::GroundSpring(i), "stiffness", s.stiffness)?;
            finite(Item::GroundSpring(i), "arm", s.arm)?;
            check(Item::GroundSpring(i), "loss_factor", s.loss_factor)?;
        }
        for (i, d) in self.dashpots.iter().enumerate() {
            check(Item::Dashpot(i), "coefficient", d.coefficient)?;
            finite(Item::Dashpot(i), "arm_a", d.arm_a)?;
            finite(Item::Dashpot(i), "arm_b", d.arm_b)?;
        }
        for (i, d) in self.ground_dashpots.iter().enumerate() {
            check(Item::GroundDashpot(i), "coefficient", d.coefficient)?;
            finite(Item::GroundDashpot(i), "arm", d.arm)?;
        }
        for (i, s) in self.rotational_ground_springs.iter().enumerate() {
            check(Item::RotationalGroundSpring(i), "stiffness", s.stiffness)?;
        }
        for (i, m) in self.masses.iter().enumerate() {
            check(Item::Mass(i), "mass", m.mass)?;
            check(Item::Mass(i), "rotary_inertia", m.rotary_inertia)?;
            finite(Item::Mass(i), "offset", m.offset)?;
        }
        for (item, p) in self.attachment_points() {
            self.locate(item, p)?;
        }
        Ok(())
    }

    /// Validates a point and returns its coordinate clamped into `[0, L]`.
    pub(crate) fn locate(&self, item: Item, p: FePoint) -> Result<f64, FeError> {
        let beam = self.beams.get(p.beam).ok_or(FeError::UnknownBeam {
            item,
            beam: p.beam,
            beams: self.beams.len(),
        })?;
        let length = beam.length();
        let tol = point_tolerance(length);
        if !(p.x.is_finite() && p.x >= -tol && p.x <= length + tol) {
            return Err(FeError::PointOutsideBeam {
                item,
                beam: p.beam,
                name: beam.name.clone(),
                x: p.x,
                length,
            });
        }
        Ok(p.x.clamp(0.0, length))
    }
}

/// Two coordinates on a beam of length `length` closer than this are the same point; a point
/// this far outside `[0, L]` is still accepted (and clamped), so that sums of segment lengths
/// that round differently do not reject a point placed at the end.
pub(crate) fn point_tolerance(length: f64) -> f64 {
    1e-9 * length
}
