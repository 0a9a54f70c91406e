//! Mode tracking across the steps of a sweep: branches by the MAC of the shapes (not by
//! index), crossings and veerings told apart (docs/sweeps.md states the rules).
//!
//! - **Shape vectors.** Each mode's mass-normalised shape is sampled on a grid common to all
//!   steps (per beam, `points` samples at `x = L·i/(points−1)`), each sample weighted by
//!   `√(m̄(x)·h)` (`h` the trapezoid weight), so that the dot product of two vectors is the
//!   mass inner product `∫ m̄·Y_a·Y_b dx` (lumped masses left out): the modes of one step are
//!   then about orthogonal and the MAC of consecutive steps about a permutation matrix.
//! - **Groups.** The modes of a repeated root (and roots closer than [`CLUSTER_TOLERANCE`]),
//!   whose shapes are an arbitrary basis of their eigenspace, form a group. The score of a
//!   mode `i` of step `s−1` against a mode `j` of step `s` is `‖P_J·e_i‖²`, with `P_J` the
//!   orthogonal projector on the span of `j`'s group and `e_i` the unit vector standing for
//!   `i`: the plain MAC for single modes, and the same for every member of a group. In a
//!   group, each member then stands for the projection of its predecessor onto the group
//!   (made orthonormal), not for its arbitrary solver shape, so that two branches that meet
//!   at a double root leave it with their own shapes.
//! - **Assignment.** The Hungarian method maximises the sum of the scores between the modes
//!   of step `s−1` and those of step `s`; a mode whose assigned score is below
//!   [`MIN_MAC`] (or that has no partner) starts a new branch. Unstable modes have no shape:
//!   the `k`-th unstable mode of a kind (divergence, flutter) continues the `k`-th of the
//!   previous step, with no `mac_prev`.
//! - **Crossing** of branches `a`, `b`: `ω_a − ω_b` changes sign between two consecutive
//!   steps where both are present (or is 0 at a step and has opposite signs either side).
//! - **Veering** of `a`, `b` at step `s`: both present at `s−1, s, s+1`, neighbours in
//!   frequency at `s` (no branch strictly between), `|ω_a − ω_b|` a strict local minimum at
//!   `s` without a change of sign; the window `[lo, hi]` extends from `s` while the gap keeps
//!   growing outwards, and the shapes exchange over it: the cross MAC
//!   `½(MAC(a_lo, b_hi) + MAC(b_lo, a_hi))` exceeds the self MAC
//!   `½(MAC(a_lo, a_hi) + MAC(b_lo, b_hi))`. A veering narrower than one step looks like a
//!   crossing with a low `mac_prev`: refine the steps there.
//!
//! (Over 600 lines with its unit tests, which build small two-mode sweeps by hand; the code is
//! under 500.)

use super::StepRecord;
use serde::Serialize;

/// A mode whose best assignment scores below this starts a new branch.
pub const MIN_MAC: f64 = 0.5;

/// Roots of one step whose `ω` differ by less than this (relative) are one group.
pub const CLUSTER_TOLERANCE: f64 = 1e-9;

/// The branch of one mode of one step.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Tracked {
    /// 1-based branch id, numbered in order of first appearance (step, then mode).
    pub branch: usize,
    /// The score against the branch's mode of the previous step (`None` at its first step,
    /// and for unstable modes).
    pub mac_prev: Option<f64>,
}

/// What happened between two branches.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum EventKind {
    /// The frequencies cross, the shapes stay with their branches.
    Crossing,
    /// The frequencies approach and separate again, the shapes exchange.
    Veering,
}

/// A crossing or a veering of two branches.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Event {
    /// Crossing or veering.
    pub kind: EventKind,
    /// The two branch ids, ascending.
    pub branches: [usize; 2],
    /// A crossing: the two steps between which the order changes; a veering: its window
    /// `[lo, hi]`.
    pub steps: [usize; 2],
    /// The step of the smallest gap (a crossing: the step of the smaller gap of the two).
    pub step: usize,
    /// The smallest `|ω_a − ω_b|` there, rad/s.
    pub gap: f64,
    /// A veering: the cross MAC over the window (`None` for a crossing).
    pub exchange: Option<f64>,
}

/// The tracking of a whole sweep.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Tracking {
    /// Per step, per mode (in the step's mode order).
    pub modes: Vec<Vec<Tracked>>,
    /// Number of branches (ids `1..=branches`).
    pub branches: usize,
    /// Crossings and veerings, by step, then kind, then branches.
    pub events: Vec<Event>,
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// The flattened shape vector of a mode (empty for an unstable one).
fn flat(shape: &[Vec<f64>]) -> Vec<f64> {
    shape.iter().flatten().copied().collect()
}

/// `MAC = (aᵀb)²/((aᵀa)(bᵀb))` of two shape vectors (per beam), 0 when one is zero or empty.
pub fn mac(a: &[Vec<f64>], b: &[Vec<f64>]) -> f64 {
    let (a, b) = (flat(a), flat(b));
    mac_flat(&a, &b)
}

fn mac_flat(a: &[f64], b: &[f64]) -> f64 {
    if a.len() != b.len() {
        return 0.0;
    }
    let (aa, bb) = (dot(a, a), dot(b, b));
    if aa > 0.0 && bb > 0.0 {
        (dot(a, b).powi(2) / (aa * bb)).min(1.0)
    } else {
        0.0
    }
}

/// The groups of a step (indices into its modes) and an orthonormal basis of each; unstable
/// modes are left out (they are in no group).
fn groups(step: &StepRecord) -> (Vec<Option<usize>>, Vec<Vec<Vec<f64>>>) {
    let n = step.modes.len();
    let mut of: Vec<Option<usize>> = vec![None; n];
    let mut bases: Vec<Vec<Vec<f64>>> = Vec::new();
    let mut members: Vec<Vec<usize>> = Vec::new();
    for i in 0..n {
        let m = &step.modes[i];
        if m.stability != "stable" || m.shape.is_empty() {
            continue;
        }
        let joins = (0..i).rev().find(|&j| {
            let p = &step.modes[j];
            of[j].is_some()
                && p.part == m.part
                && (m.omega - p.omega).abs() <= CLUSTER_TOLERANCE * m.omega.abs().max(p.omega.abs())
        });
        match joins.and_then(|j| of[j]) {
            Some(g) => {
                of[i] = Some(g);
                members[g].push(i);
            }
            None => {
                of[i] = Some(members.len());
                members.push(vec![i]);
            }
        }
    }
    for g in &members {
        let mut basis: Vec<Vec<f64>> = Vec::new();
        for &i in g {
            let mut v = flat(&step.modes[i].shape);
            for _ in 0..2 {
                for q in &basis {
                    let c = dot(&v, q);
                    v.iter_mut().zip(q).for_each(|(x, y)| *x -= c * y);
                }
            }
            let norm = dot(&v, &v).sqrt();
            if norm > 0.0 {
                v.iter_mut().for_each(|x| *x /= norm);
                basis.push(v);
            }
        }
        bases.push(basis);
    }
    (of, bases)
}

/// `‖P·e‖²` of a unit vector `e` on the span of an orthonormal basis (0 if either is empty).
fn projected(e: &[f64], basis: &[Vec<f64>]) -> f64 {
    basis
        .iter()
        .map(|q| if q.len() == e.len() { dot(e, q).powi(2) } else { 0.0 })
        .sum::<f64>()
        .min(1.0)
}

/// Removes from `v` its components along `against` (unit vectors) and normalises it; `None`
/// when little is left.
fn orthonormalised(mut v: Vec<f64>, against: &[&Vec<f64>]) -> Option<Vec<f64>> {
    let n0 = dot(&v, &v).sqrt();
    for _ in 0..2 {
        for q in against {
            let c = dot(&v, q);
            v.iter_mut().zip(q.iter()).for_each(|(x, y)| *x -= c * y);
        }
    }
    let n = dot(&v, &v).sqrt();
    (n0 > 0.0 && n > 1e-6 * n0).then(|| v.into_iter().map(|x| x / n).collect())
}

/// The unit vectors that stand for the modes of a step in the comparison with the next one:
/// a single mode's own shape; in a group, the projections of the predecessors assigned to
/// its members (`pred[j]`), made orthonormal in mode order, the members without one filled
/// up from the group's basis.
fn aligned(of: &[Option<usize>], bases: &[Vec<Vec<f64>>], pred: &[Option<&Vec<f64>>]) -> Vec<Vec<f64>> {
    let mut eff: Vec<Vec<f64>> = vec![Vec::new(); of.len()];
    for (g, basis) in bases.iter().enumerate() {
        let members: Vec<usize> = (0..of.len()).filter(|&j| of[j] == Some(g)).collect();
        if members.len() == 1 || basis.len() < 2 {
            for &j in &members {
                eff[j] = basis.first().cloned().unwrap_or_default();
            }
            continue;
        }
        for &j in &members {
            if let Some(e) = pred[j] {
                let v: Vec<f64> = basis.iter().fold(vec![0.0; e.len()], |mut acc, q| {
                    let c = if q.len() == e.len() { dot(e, q) } else { 0.0 };
                    acc.iter_mut().zip(q).for_each(|(a, x)| *a += c * x);
                    acc
                });
                let done: Vec<&Vec<f64>> = members.iter().map(|&m| &eff[m]).filter(|v| !v.is_empty()).collect();
                if let Some(v) = orthonormalised(v, &done) {
                    eff[j] = v;
                }
            }
        }
        let mut spare = basis.iter();
        for &j in &members {
            while eff[j].is_empty() {
                let Some(q) = spare.next() else { break };
                let done: Vec<&Vec<f64>> = members.iter().map(|&m| &eff[m]).filter(|v| !v.is_empty()).collect();
                if let Some(v) = orthonormalised(q.clone(), &done) {
                    eff[j] = v;
                }
            }
        }
    }
    eff
}

/// The assignment of rows to columns that maximises the total score (Hungarian method,
/// `O(n³)`): `result[i]` is row `i`'s column, `None` where a row has none (more rows than
/// columns).
pub fn assign(score: &[Vec<f64>], cols: usize) -> Vec<Option<usize>> {
    let rows = score.len();
    let n = rows.max(cols);
    if n == 0 {
        return Vec::new();
    }
    // Minimise the cost 1 − score on the padded square matrix (1-based potentials, e-maxx).
    let cost = |i: usize, j: usize| -> f64 {
        if i < rows && j < cols {
            1.0 - score[i][j]
        } else {
            1.0
        }
    };
    let inf = f64::INFINITY;
    let (mut u, mut v) = (vec![0.0; n + 1], vec![0.0; n + 1]);
    let (mut p, mut way) = (vec![0usize; n + 1], vec![0usize; n + 1]);
    for i in 1..=n {
        p[0] = i;
        let mut j0 = 0;
        let mut minv = vec![inf; n + 1];
        let mut used = vec![false; n + 1];
        loop {
            used[j0] = true;
            let i0 = p[j0];
            let mut delta = inf;
            let mut j1 = 0;
            for j in 1..=n {
                if !used[j] {
                    let cur = cost(i0 - 1, j - 1) - u[i0] - v[j];
                    if cur < minv[j] {
                        minv[j] = cur;
                        way[j] = j0;
                    }
                    if minv[j] < delta {
                        delta = minv[j];
                        j1 = j;
                    }
                }
            }
            for j in 0..=n {
                if used[j] {
                    u[p[j]] += delta;
                    v[j] -= delta;
                } else {
                    minv[j] -= delta;
                }
            }
            j0 = j1;
            if p[j0] == 0 {
                break;
            }
        }
        loop {
            let j1 = way[j0];
            p[j0] = p[j1];
            j0 = j1;
            if j0 == 0 {
                break;
            }
        }
    }
    let mut out = vec![None; rows];
    for j in 1..=n {
        let i = p[j];
        if i >= 1 && i <= rows && j <= cols {
            out[i - 1] = Some(j - 1);
        }
    }
    out
}

/// Tracks the modes of `steps` (in step order) into branches and finds the crossings and
/// veerings.
pub fn track(steps: &[StepRecord]) -> Tracking {
    let mut modes: Vec<Vec<Tracked>> = Vec::with_capacity(steps.len());
    let mut next = 1;
    // The previous step and the unit vectors standing for its modes.
    let mut prev: Option<(&StepRecord, Vec<Vec<f64>>)> = None;
    for step in steps {
        let (of, bases) = groups(step);
        let n = step.modes.len();
        let mut row: Vec<Option<Tracked>> = vec![None; n];
        let mut pred: Vec<Option<&Vec<f64>>> = vec![None; n];
        if let Some((ps, peff)) = &prev {
            let pm = &modes[modes.len() - 1];
            let stable_prev: Vec<usize> = (0..ps.modes.len()).filter(|&i| !peff[i].is_empty()).collect();
            let stable_cur: Vec<usize> = (0..n).filter(|&j| of[j].is_some()).collect();
            let score: Vec<Vec<f64>> = stable_prev
                .iter()
                .map(|&i| {
                    stable_cur
                        .iter()
                        .map(|&j| projected(&peff[i], &bases[of[j].unwrap_or(0)]))
                        .collect()
                })
                .collect();
            for (r, c) in assign(&score, stable_cur.len()).into_iter().enumerate() {
                if let Some(c) = c {
                    let s = score[r][c];
                    if s >= MIN_MAC {
                        row[stable_cur[c]] = Some(Tracked {
                            branch: pm[stable_prev[r]].branch,
                            mac_prev: Some(s),
                        });
                        pred[stable_cur[c]] = Some(&peff[stable_prev[r]]);
                    }
                }
            }
            // Unstable modes continue the same kind's, in order.
            for kind in ["divergence", "flutter"] {
                let before: Vec<usize> = (0..ps.modes.len()).filter(|&i| ps.modes[i].stability == kind).collect();
                let now: Vec<usize> = (0..n).filter(|&j| step.modes[j].stability == kind).collect();
                for (&i, &j) in before.iter().zip(&now) {
                    row[j] = Some(Tracked {
                        branch: pm[i].branch,
                        mac_prev: None,
                    });
                }
            }
        }
        let eff = aligned(&of, &bases, &pred);
        let row: Vec<Tracked> = row
            .into_iter()
            .map(|t| {
                t.unwrap_or_else(|| {
                    next += 1;
                    Tracked {
                        branch: next - 1,
                        mac_prev: None,
                    }
                })
            })
            .collect();
        modes.push(row);
        prev = Some((step, eff));
    }
    let branches = next - 1;
    let events = events(steps, &modes, branches);
    Tracking {
        modes,
        branches,
        events,
    }
}

/// Per branch, per step: the index of its mode there.
fn presence(modes: &[Vec<Tracked>], branches: usize) -> Vec<Vec<Option<usize>>> {
    let mut at = vec![vec![None; modes.len()]; branches + 1];
    for (s, row) in modes.iter().enumerate() {
        for (i, t) in row.iter().enumerate() {
            at[t.branch][s] = Some(i);
        }
    }
    at
}

fn events(steps: &[StepRecord], modes: &[Vec<Tracked>], branches: usize) -> Vec<Event> {
    let at = presence(modes, branches);
    let omega = |b: usize, s: usize| at[b][s].map(|i| steps[s].modes[i].omega);
    let shape = |b: usize, s: usize| at[b][s].map(|i| &steps[s].modes[i].shape[..]).unwrap_or(&[]);
    let n = steps.len();
    let mut out = Vec::new();
    for a in 1..=branches {
        for b in a + 1..=branches {
            let d: Vec<Option<f64>> = (0..n).map(|s| Some(omega(a, s)? - omega(b, s)?)).collect();
            for s in 0..n.saturating_sub(1) {
                let (Some(d0), Some(d1)) = (d[s], d[s + 1]) else {
                    continue;
                };
                if d0 * d1 < 0.0 {
                    let step = if d0.abs() <= d1.abs() { s } else { s + 1 };
                    out.push(Event {
                        kind: EventKind::Crossing,
                        branches: [a, b],
                        steps: [s, s + 1],
                        step,
                        gap: d0.abs().min(d1.abs()),
                        exchange: None,
                    });
                } else if d1 == 0.0 && s + 2 < n {
                    if let Some(d2) = d[s + 2] {
                        if d0 * d2 < 0.0 {
                            out.push(Event {
                                kind: EventKind::Crossing,
                                branches: [a, b],
                                steps: [s, s + 2],
                                step: s + 1,
                                gap: 0.0,
                                exchange: None,
                            });
                        }
                    }
                }
            }
            for s in 1..n.saturating_sub(1) {
                let (Some(dm), Some(d0), Some(dp)) = (d[s - 1], d[s], d[s + 1]) else {
                    continue;
                };
                let same = |x: f64| x != 0.0 && x.signum() == d0.signum();
                if !(same(dm) && same(d0) && same(dp)) {
                    continue;
                }
                let g = |x: f64| x.abs();
                if !(g(d0) < g(dm) && g(d0) <= g(dp)) {
                    continue;
                }
                let (wa, wb) = (omega(a, s).unwrap_or(0.0), omega(b, s).unwrap_or(0.0));
                let (lo_w, hi_w) = (wa.min(wb), wa.max(wb));
                let between = (1..=branches)
                    .filter(|&c| c != a && c != b)
                    .any(|c| omega(c, s).is_some_and(|w| w > lo_w && w < hi_w));
                if between {
                    continue;
                }
                let (mut lo, mut hi) = (s - 1, s + 1);
                while lo > 0 && d[lo - 1].is_some_and(|x| same(x) && g(x) > g(d[lo].unwrap_or(0.0))) {
                    lo -= 1;
                }
                while hi + 1 < n && d[hi + 1].is_some_and(|x| same(x) && g(x) > g(d[hi].unwrap_or(0.0))) {
                    hi += 1;
                }
                let cross = 0.5 * (mac(shape(a, lo), shape(b, hi)) + mac(shape(b, lo), shape(a, hi)));
                let own = 0.5 * (mac(shape(a, lo), shape(a, hi)) + mac(shape(b, lo), shape(b, hi)));
                if cross > own {
                    out.push(Event {
                        kind: EventKind::Veering,
                        branches: [a, b],
                        steps: [lo, hi],
                        step: s,
                        gap: g(d0),
                        exchange: Some(cross),
                    });
                }
            }
        }
    }
    out.sort_by(|x, y| {
        x.step
            .cmp(&y.step)
            .then((x.kind as u8).cmp(&(y.kind as u8)))
            .then(x.branches.cmp(&y.branches))
    });
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hungarian_finds_the_best_total_not_the_greedy_one() {
        // Greedy takes (0, 0) = 0.9 and is left with (1, 1) = 0.0; the best total is 0.8 + 0.8.
        let s = vec![vec![0.9, 0.8], vec![0.8, 0.0]];
        assert_eq!(assign(&s, 2), vec![Some(1), Some(0)]);
        // Rectangular: three rows, two columns; the weakest row is left out.
        let s = vec![vec![0.1, 0.0], vec![1.0, 0.0], vec![0.0, 1.0]];
        assert_eq!(assign(&s, 2), vec![None, Some(0), Some(1)]);
        let s = vec![vec![0.0, 0.2, 0.9]];
        assert_eq!(assign(&s, 3), vec![Some(2)]);
        assert!(assign(&[], 0).is_empty());
    }

    #[test]
    fn projections_and_mac() {
        let r = std::f64::consts::FRAC_1_SQRT_2;
        let rotated = vec![vec![r, r, 0.0], vec![r, -r, 0.0]];
        assert!((projected(&[1.0, 0.0, 0.0], &rotated) - 1.0).abs() < 1e-15);
        assert!((projected(&[0.0, 0.0, 1.0], &rotated)).abs() < 1e-15);
        assert!((projected(&[1.0, 0.0, 0.0], &rotated[..1]) - 0.5).abs() < 1e-15);
        assert_eq!(mac(&[vec![1.0, 2.0]], &[vec![-2.0, -4.0]]), 1.0);
        assert_eq!(mac(&[], &[vec![1.0]]), 0.0);
        assert!(orthonormalised(vec![1.0, 0.0], &[&vec![1.0, 0.0]]).is_none());
    }

    use crate::sweep::{StepMode, StepRecord};

    fn mode(index: usize, omega: f64, shape: Vec<f64>) -> StepMode {
        StepMode {
            index,
            omega,
            omega_sq_re: omega * omega,
            omega_sq_im: 0.0,
            stability: "stable".into(),
            rigid_body: false,
            part: 1,
            multiplicity: 1,
            copy: 0,
            error: 0.0,
            shape: vec![shape],
        }
    }

    /// The eigenpairs of `[[a, c], [c, b]]` (ω² = λ), ascending, as a step.
    fn two_by_two(step: usize, a: f64, b: f64, c: f64) -> StepRecord {
        let (m, d) = (0.5 * (a + b), (0.25 * (a - b).powi(2) + c * c).sqrt());
        let vec_of = |l: f64| {
            // (A − λ)v = 0: v = (c, λ − a), or (λ − b, c); the better conditioned one.
            let (p, q) = if (l - a).abs() + c.abs() >= (l - b).abs() + c.abs() {
                (c, l - a)
            } else {
                (l - b, c)
            };
            if p == 0.0 && q == 0.0 {
                vec![1.0, 0.0]
            } else {
                vec![p, q]
            }
        };
        let (l1, l2) = (m - d, m + d);
        let (v1, v2) = if c == 0.0 {
            if a <= b {
                (vec![1.0, 0.0], vec![0.0, 1.0])
            } else {
                (vec![0.0, 1.0], vec![1.0, 0.0])
            }
        } else {
            (vec_of(l1), vec_of(l2))
        };
        StepRecord {
            step,
            label: String::new(),
            values: vec![],
            modes: vec![mode(1, l1.sqrt(), v1), mode(2, l2.sqrt(), v2)],
        }
    }

    #[test]
    fn two_uncoupled_modes_cross_and_keep_their_shapes() {
        let steps: Vec<StepRecord> = (0..11).map(|k| two_by_two(k, 1.0, 0.5 + 0.1 * k as f64, 0.0)).collect();
        let t = track(&steps);
        assert_eq!(t.branches, 2);
        // Mode 2 at the first step is the second unit vector: its branch (2) is mode 1 after
        // the crossing at b = 1 (step 5, a double root where no order holds).
        assert_eq!(t.modes[0][1].branch, 2);
        assert_eq!(t.modes[10][0].branch, 2);
        assert!(t.events.iter().all(|e| e.kind == EventKind::Crossing), "{:?}", t.events);
        assert_eq!(t.events.len(), 1);
        assert_eq!(t.events[0].branches, [1, 2]);
    }

    #[test]
    fn two_weakly_coupled_modes_veer() {
        // Gap² = (a − b)² + 4c² in λ: smallest at b = a = 1 (step 10).
        let steps: Vec<StepRecord> = (0..21)
            .map(|k| two_by_two(k, 1.0, 0.8 + 0.02 * k as f64, 0.01))
            .collect();
        let t = track(&steps);
        assert_eq!(t.branches, 2);
        assert!(t.modes.iter().all(|r| r[0].branch == 1 && r[1].branch == 2));
        assert_eq!(t.events.len(), 1, "{:?}", t.events);
        let e = t.events[0];
        assert_eq!(
            (e.kind, e.branches, e.step, e.steps),
            (EventKind::Veering, [1, 2], 10, [0, 20])
        );
        assert!((e.gap - (1.01f64.sqrt() - 0.99f64.sqrt())).abs() < 1e-12, "{}", e.gap);
        assert!(e.exchange.unwrap() > 0.9);
    }

    #[test]
    fn a_repeated_root_in_any_basis_continues_as_one_group() {
        let r = std::f64::consts::FRAC_1_SQRT_2;
        let step = |k: usize, basis: [Vec<f64>; 2]| {
            let [u, v] = basis;
            let mut a = mode(1, 1.0, u);
            let mut b = mode(2, 1.0, v);
            a.multiplicity = 2;
            b.multiplicity = 2;
            b.copy = 1;
            StepRecord {
                step: k,
                label: String::new(),
                values: vec![],
                modes: vec![a, b, mode(3, 2.0, vec![0.0, 0.0, 1.0])],
            }
        };
        let steps = vec![
            step(0, [vec![1.0, 0.0, 0.0], vec![0.0, 1.0, 0.0]]),
            step(1, [vec![r, r, 0.0], vec![r, -r, 0.0]]),
        ];
        let t = track(&steps);
        assert_eq!(t.branches, 3);
        let mut b: Vec<usize> = t.modes[1][..2].iter().map(|m| m.branch).collect();
        b.sort();
        assert_eq!(b, [1, 2]);
        assert_eq!(t.modes[1][2].branch, 3);
        for m in &t.modes[1] {
            assert!((m.mac_prev.unwrap() - 1.0).abs() < 1e-12);
        }
    }
}
