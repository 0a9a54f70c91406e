//! An extended-precision reference of the natural frequencies: the boundary-value problem of
//! the model assembled in double-double ([`Dd`]) and its determinant by banded LU with partial
//! pivoting, roots by a bracketing (Illinois) iteration on that determinant.
//!
//! # The equations
//!
//! These are the equations the MSTMM solver's stacked matrix holds (every element's transfer
//! equation, no condensation, long pieces split), assembled here from the validated model
//! directly — not from the topology analysis or the compiler — so that the reference shares
//! no code with the solver beyond the model reader:
//!
//! - Every beam gets nodes at `x = 0`, `x = L`, its segment boundaries and its attachment
//!   points (positions within `1e-9·L` are one point), and between them enough extra nodes
//!   that every sub-piece has `κ·h ≤ 1/2` at the design frequency, `κ = max((m̄ω²/EI)^{1/4},
//!   √(|S|/EI))`.
//! - The unknowns are the four entries `[Y, Θ, M, Q]` of the state at every node, taken just
//!   before the node (`x⁻`); at `x = 0` this is the state outside the beam, where the start
//!   condition holds.
//! - Per sub-piece from node `i` to node `i + 1`: `U(h)·J_i·Z_i − Z_{i+1} = 0`, with
//!   `U(h) = exp(A·h)` and `A = [[0,1,0,0],[0,0,1/EI,0],[0,0,0,1],[m̄ω²,0,S/EI,0]]`
//!   (`docs/theory.md` §2.1), summed as a Taylor series in double-double (`‖A·h‖ ≤ 1` in the
//!   natural scaling, 32 terms, truncation below `10⁻³³`); `J_i` is the jump at the node:
//!   `ΔQ = (m ω² − K_ground)·Y + Σ K·(Y_other − Y)` (lumped masses, ground springs, springs
//!   between beams, the force each puts on the beam) and `ΔM = (k_rot − Jω²)·Θ`
//!   (`docs/theory.md` §4: `Q⁺ − Q⁻ = F`, `M⁺ − M⁻ = −C` for a point force `F` and couple `C`).
//! - Under the inertial and the dead axial model the state is `[Y, Θ, M, V]`, `A` is
//!   `A_V = [[0,1,0,0],[0,0,1/EI,0],[0,S,0,1],[m̄ω²,0,0,0]]` (`docs/theory.md` §6.1), and the
//!   start node of a beam with a follower thrust `T` (inertial) has the jump `ΔV = T·Θ`.
//! - The start condition on `Z_0`, and the end condition on `J_N·Z_N` (the state outside the
//!   end): two known-zero entries each (free `M = Q = 0`, pinned `Y = M = 0`, clamped
//!   `Y = Θ = 0`, sliding `Θ = Q = 0`).
//!
//! That is `4(N+1)` equations for `4(N+1)` unknowns per beam. Its determinant is an entire
//! function of `ω²` that vanishes exactly at the natural frequencies (a non-trivial null vector
//! is a non-trivial mode and conversely), so its sign changes at every simple root. Columns are
//! ordered by `x` over all beams and rows by the first column they touch, which keeps the
//! matrix banded for models whose springs join nearby points (the booster's join equal `x`);
//! rows and columns are scaled by powers of two (exact) chosen once per root.
//!
//! ```
//! use mstmm_testkit::reference::Reference;
//! use mstmm_topology::Model;
//!
//! // Pinned–pinned beam: ω₁ = (π/L)²·√(EI/m̄) = π² for L = EI = m̄ = 1.
//! let model = Model::from_json(r#"{"beams": [{"name": "b", "start": "pinned", "end": "pinned",
//!     "segments": [{"length": 1.0, "EI": 1.0, "mass_per_length": 1.0}]}]}"#).unwrap();
//! let pi2 = std::f64::consts::PI.powi(2);
//! let mut r = Reference::new(&model, 2.0 * pi2);
//! let w = r.root_in(0.9 * pi2, 1.1 * pi2).expect("a sign change");
//! assert!((w / pi2 - 1.0).abs() < 4e-16);
//! ```

use crate::dd::{exponent, Dd};
use mstmm_elements::{PointElement, ShearEntry};
use mstmm_topology::model::ValidModel;
use mstmm_topology::BoundaryCondition;

mod det;

/// Largest `κ·h` of a sub-piece at the design frequency.
pub const SUB_PIECE_KAPPA_L: f64 = 0.5;
/// Taylor terms of `exp(A·h)`.
const TAYLOR_TERMS: usize = 32;

/// A determinant `sign · mantissa · 2^exponent` with `1 ≤ mantissa < 2` (or zero).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DdDet {
    /// `+1`, `−1`, or `0` for a singular matrix.
    pub sign: f64,
    /// `|det| / 2^exponent`, in `[1, 2)`.
    pub mantissa: Dd,
    /// Binary exponent.
    pub exponent: i64,
}

impl DdDet {
    /// The value scaled by `2^(−shift)`, as an `f64` (for secant steps).
    pub fn scaled(&self, shift: i64) -> f64 {
        if self.sign == 0.0 {
            return 0.0;
        }
        let e = (self.exponent - shift).clamp(-1000, 1000) as i32;
        self.sign * self.mantissa.to_f64() * crate::dd::pow2(e)
    }
}

#[derive(Debug, Clone)]
struct Jump {
    /// Σ ground spring stiffness.
    k_ground: f64,
    /// Σ lumped mass.
    mass: f64,
    /// Σ rotational spring stiffness.
    k_rot: f64,
    /// Σ rotary inertia.
    inertia: f64,
    /// Springs to other nodes: `(first column of the other node, K)`.
    springs: Vec<(usize, f64)>,
    /// Follower thrust `T` at this node (a beam start under the inertial model): `ΔV = T·Θ`.
    follower: f64,
}

impl Jump {
    fn empty() -> Self {
        Jump {
            k_ground: 0.0,
            mass: 0.0,
            k_rot: 0.0,
            inertia: 0.0,
            springs: Vec::new(),
            follower: 0.0,
        }
    }
    /// `(f, c)`: `ΔQ = f·Y + Σ K·Y_other`, `ΔM = c·Θ`.
    fn coefficients(&self, omega_sq: Dd) -> (Dd, Dd) {
        let k_springs: Dd = self.springs.iter().fold(Dd::ZERO, |a, (_, k)| a + Dd::new(*k));
        let f = omega_sq * Dd::new(self.mass) - Dd::new(self.k_ground) - k_springs;
        let c = Dd::new(self.k_rot) - omega_sq * Dd::new(self.inertia);
        (f, c)
    }
}

#[derive(Debug, Clone)]
enum Group {
    /// Known-zero entries of the state at column `col`.
    Start { col: usize, zero: [bool; 4] },
    /// Sub-piece from the node at `from` to the node at `to`.
    Transfer {
        from: usize,
        to: usize,
        node: usize,
        ei: Dd,
        mass: Dd,
        axial: Dd,
        length: Dd,
        /// The state's fourth entry is `V = Q − S·Θ` (inertial and dead models).
        v_state: bool,
    },
    /// Known-zero entries of `J·Z` at the end node `col`.
    End { col: usize, node: usize, zero: [bool; 4] },
}

/// The reference system of one model at frequencies up to a design frequency.
#[derive(Debug, Clone)]
pub struct Reference {
    n: usize,
    kl: usize,
    ku: usize,
    groups: Vec<(usize, Group)>,
    jumps: Vec<Jump>,
    band: Vec<Dd>,
    row_scale: Vec<i32>,
    col_scale: Vec<i32>,
    omega_design: f64,
    /// Determinant evaluations so far.
    pub evaluations: usize,
}

fn known_zero(bc: BoundaryCondition) -> [bool; 4] {
    bc.known_zero()
}

impl Reference {
    /// Builds the reference of `model` for frequencies up to `omega_design` (rad/s).
    pub fn new(model: &ValidModel, omega_design: f64) -> Self {
        let w2 = omega_design * omega_design;
        // Stations: attachment positions per beam, merged within 1e-9·L.
        let mut stations: Vec<Vec<f64>> = vec![Vec::new(); model.beams.len()];
        let station_of = |beam: usize, x: f64, stations: &mut Vec<Vec<f64>>| -> f64 {
            let tol = 1e-9 * model.beams[beam].length;
            if let Some(s) = stations[beam].iter().find(|s| (**s - x).abs() <= tol) {
                return *s;
            }
            stations[beam].push(x);
            x
        };
        // Resolve every attachment to its station first.
        let mut spring_points = Vec::new();
        for s in &model.springs {
            let a = station_of(s.a.beam, s.a.x, &mut stations);
            let b = station_of(s.b.beam, s.b.x, &mut stations);
            spring_points.push(((s.a.beam, a), (s.b.beam, b), s.element.stiffness()));
        }
        let mut point_items = Vec::new();
        for p in &model.points {
            let x = station_of(p.at.beam, p.at.x, &mut stations);
            point_items.push(((p.at.beam, x), p.element));
        }
        // Nodes per beam: (position, segment index of the interval that starts here).
        let mut nodes: Vec<Vec<(Dd, f64)>> = Vec::new();
        let mut node_segment: Vec<Vec<usize>> = Vec::new();
        for (b, beam) in model.beams.iter().enumerate() {
            let mut bounds = vec![Dd::ZERO];
            for s in &beam.segments {
                let last = *bounds.last().unwrap_or(&Dd::ZERO);
                bounds.push(last + Dd::new(s.length()));
            }
            // Breakpoints: segment boundaries and stations, ascending, deduplicated.
            let mut pts: Vec<(Dd, f64)> = bounds.iter().map(|d| (*d, d.to_f64())).collect();
            for &x in &stations[b] {
                if !pts.iter().any(|(_, f)| *f == x) {
                    pts.push((Dd::new(x), x));
                }
            }
            pts.sort_by(|p, q| (p.0 - q.0).hi.total_cmp(&0.0));
            // Refine every interval.
            let mut list: Vec<(Dd, f64)> = Vec::new();
            let mut segs = Vec::new();
            for w in pts.windows(2) {
                let (x0, x1) = (w[0].0, w[1].0);
                let h = x1 - x0;
                if h.hi <= 0.0 {
                    continue;
                }
                let mid = (x0 + h.mul_pow2(-1)).to_f64();
                let k = bounds
                    .windows(2)
                    .position(|bw| mid >= bw[0].to_f64() && mid <= bw[1].to_f64())
                    .unwrap_or(beam.segments.len() - 1);
                let s = &beam.segments[k];
                let kappa = (s.mass_per_length() * w2 / s.ei())
                    .sqrt()
                    .sqrt()
                    .max((s.axial_force().abs() / s.ei()).sqrt());
                let m = ((kappa * h.to_f64() / SUB_PIECE_KAPPA_L).ceil() as usize).max(1);
                let step = h.div_f64(m as f64);
                for j in 0..m {
                    let x = x0 + step * Dd::new(j as f64);
                    list.push((x, if j == 0 { w[0].1 } else { x.to_f64() }));
                    segs.push(k);
                }
            }
            let end = *pts.last().unwrap_or(&(Dd::ZERO, 0.0));
            list.push(end);
            nodes.push(list);
            node_segment.push(segs);
        }
        // Columns: nodes of all beams ordered by x, then beam.
        let mut order: Vec<(f64, usize, usize)> = Vec::new();
        for (b, list) in nodes.iter().enumerate() {
            for (i, (x, _)) in list.iter().enumerate() {
                order.push((x.to_f64(), b, i));
            }
        }
        order.sort_by(|p, q| p.0.total_cmp(&q.0).then(p.1.cmp(&q.1)).then(p.2.cmp(&q.2)));
        let mut col: Vec<Vec<usize>> = nodes.iter().map(|l| vec![0; l.len()]).collect();
        for (rank, &(_, b, i)) in order.iter().enumerate() {
            col[b][i] = 4 * rank;
        }
        let n = 4 * order.len();
        let node_at = |b: usize, x: f64| -> usize {
            nodes[b]
                .iter()
                .position(|(_, f)| *f == x)
                .expect("every station is a node")
        };
        // Jumps per node (indexed by column / 4).
        let mut jumps = vec![Jump::empty(); order.len()];
        for &((ba, xa), (bb, xb), k) in &spring_points {
            let (ca, cb) = (col[ba][node_at(ba, xa)], col[bb][node_at(bb, xb)]);
            jumps[ca / 4].springs.push((cb, k));
            jumps[cb / 4].springs.push((ca, k));
        }
        for &((b, x), e) in &point_items {
            let j = &mut jumps[col[b][node_at(b, x)] / 4];
            match e {
                PointElement::GroundSpring { stiffness, arm } => {
                    assert!(
                        arm == 0.0,
                        "the reference has no rigid-body arms (ground spring at arm {arm})"
                    );
                    j.k_ground += stiffness
                }
                PointElement::DampedGroundSpring { .. } => {
                    panic!("the reference is undamped (a damped ground spring)")
                }
                PointElement::RotationalGroundSpring { stiffness } => j.k_rot += stiffness,
                PointElement::LumpedMass {
                    mass,
                    rotary_inertia,
                    offset,
                } => {
                    assert!(
                        offset == 0.0,
                        "the reference has no rigid-body offsets (mass at offset {offset})"
                    );
                    j.mass += mass;
                    j.inertia += rotary_inertia;
                }
            }
        }
        for (b, beam) in model.beams.iter().enumerate() {
            if let Some(t) = beam.follower_thrust() {
                jumps[col[b][0] / 4].follower += t;
            }
        }
        // Row groups.
        let mut groups = Vec::new();
        for (b, beam) in model.beams.iter().enumerate() {
            let list = &nodes[b];
            groups.push(Group::Start {
                col: col[b][0],
                zero: known_zero(beam.start),
            });
            for i in 0..list.len() - 1 {
                let s = &beam.segments[node_segment[b][i]];
                groups.push(Group::Transfer {
                    from: col[b][i],
                    to: col[b][i + 1],
                    node: col[b][i] / 4,
                    ei: Dd::new(s.ei()),
                    mass: Dd::new(s.mass_per_length()),
                    axial: Dd::new(s.axial_force()),
                    length: list[i + 1].0 - list[i].0,
                    v_state: s.shear_entry() == ShearEntry::V,
                });
            }
            let last = col[b][list.len() - 1];
            groups.push(Group::End {
                col: last,
                node: last / 4,
                zero: known_zero(beam.end),
            });
        }
        // Structural columns of each group, the row order and the bandwidths.
        let cols_of = |g: &Group| -> Vec<usize> {
            match g {
                Group::Start { col, .. } => (0..4).map(|e| col + e).collect(),
                Group::Transfer { from, to, node, .. } => {
                    let mut c: Vec<usize> = (0..4).map(|e| from + e).chain((0..4).map(|e| to + e)).collect();
                    c.extend(jumps[*node].springs.iter().map(|(o, _)| *o));
                    c
                }
                Group::End { col, node, .. } => {
                    let mut c: Vec<usize> = (0..4).map(|e| col + e).collect();
                    c.extend(jumps[*node].springs.iter().map(|(o, _)| *o));
                    c
                }
            }
        };
        let height = |g: &Group| -> usize {
            match g {
                Group::Start { zero, .. } | Group::End { zero, .. } => zero.iter().filter(|z| **z).count(),
                Group::Transfer { .. } => 4,
            }
        };
        let mut keyed: Vec<(usize, usize, Group)> = groups
            .into_iter()
            .enumerate()
            .map(|(i, g)| (cols_of(&g).into_iter().min().unwrap_or(0), i, g))
            .collect();
        keyed.sort_by_key(|(k, i, _)| (*k, *i));
        let mut placed = Vec::new();
        let mut row = 0;
        let (mut kl, mut ku) = (0usize, 0usize);
        for (_, _, g) in keyed {
            let h = height(&g);
            for c in cols_of(&g) {
                for r in row..row + h {
                    if r > c {
                        kl = kl.max(r - c);
                    } else {
                        ku = ku.max(c - r);
                    }
                }
            }
            placed.push((row, g));
            row += h;
        }
        assert_eq!(row, n, "the reference system is square");
        let width = 2 * kl + ku + 1;
        let mut me = Reference {
            n,
            kl,
            ku,
            groups: placed,
            jumps,
            band: vec![Dd::ZERO; n * width],
            row_scale: vec![0; n],
            col_scale: vec![0; n],
            omega_design,
            evaluations: 0,
        };
        me.rescale(omega_design);
        me
    }

    /// Size of the square system.
    pub fn size(&self) -> usize {
        self.n
    }

    /// Lower and upper bandwidth before pivoting.
    pub fn bandwidths(&self) -> (usize, usize) {
        (self.kl, self.ku)
    }

    /// The design frequency.
    pub fn omega_design(&self) -> f64 {
        self.omega_design
    }

    #[inline]
    fn idx(&self, r: usize, c: usize) -> usize {
        let w = 2 * self.kl + self.ku + 1;
        debug_assert!(c + self.kl >= r && c <= r + self.kl + self.ku);
        r * w + (c + self.kl - r)
    }

    fn put(&mut self, r: usize, c: usize, v: Dd) {
        let i = self.idx(r, c);
        self.band[i] += v;
    }
}

type DdMat4 = [[Dd; 4]; 4];

/// `exp(A·h)` of a beam segment in double-double by its Taylor series (Horner-free: each term
/// is the previous one times `A·h/n`, `A` sparse). With `v_state` the state is `[Y, Θ, M, V]`,
/// `V = Q − S·Θ`: `A_V` has `S` at `[2][1]` (`M' = V + S·Θ`) and nothing at `[3][2]`.
pub fn expm_beam(ei: Dd, mass: Dd, axial: Dd, h: Dd, omega_sq: Dd, v_state: bool) -> DdMat4 {
    let b01 = h;
    let b12 = h / ei;
    let b23 = h;
    let b30 = mass * omega_sq * h;
    let (b21, b32) = if v_state {
        (axial * h, Dd::ZERO)
    } else {
        (Dd::ZERO, axial * h / ei)
    };
    let mut sum: DdMat4 = [[Dd::ZERO; 4]; 4];
    let mut term: DdMat4 = [[Dd::ZERO; 4]; 4];
    for i in 0..4 {
        sum[i][i] = Dd::ONE;
        term[i][i] = Dd::ONE;
    }
    for n in 1..=TAYLOR_TERMS {
        let mut next: DdMat4 = [[Dd::ZERO; 4]; 4];
        for i in 0..4 {
            let t = term[i];
            next[i][0] = t[3] * b30;
            next[i][1] = t[0] * b01 + t[2] * b21;
            next[i][2] = t[1] * b12 + t[3] * b32;
            next[i][3] = t[2] * b23;
            for j in 0..4 {
                next[i][j] = next[i][j].div_f64(n as f64);
                sum[i][j] += next[i][j];
            }
        }
        term = next;
    }
    sum
}
