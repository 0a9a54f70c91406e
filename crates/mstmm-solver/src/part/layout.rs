//! The counting region's layout: the sub-boxes between the roots found, the strip each is
//! counted on, and the caps that cover the rest of the provable region (`count_staircase`).

use super::{in_box_of, PartSolver, Root, CLUSTER_GAP};

/// The sub-boxes of one count: breakpoints `xs` (ascending, in `Re λ`), the strip height of
/// each sub-box, the caps `(first, last, height)` over runs of them, the provable height
/// bound at each sub-box's right end, and the tallest side.
pub(super) struct Layout {
    pub xs: Vec<f64>,
    pub strips: Vec<f64>,
    pub caps: Vec<(usize, usize, f64)>,
    pub bound: Vec<f64>,
    pub height: f64,
}

impl PartSolver {
    /// The layout of the count over `[z_left, z_right]` (`z_roots`: the left end the roots
    /// alone need) around the box's roots `members` (sorted by `Re λ`), with the breakpoints
    /// `extra` added where a contour failed; `full_height`: every strip as tall as the
    /// provable region at its right end (no caps).
    pub(super) fn layout(
        &self,
        members: &[Root],
        z_left: f64,
        z_roots: f64,
        z_right: f64,
        extra: &[f64],
        full_height: bool,
    ) -> Layout {
        // Sub-boxes between the roots; roots closer than `CLUSTER_GAP` (relative) share one
        // (a cluster is counted as a whole: a side between its members would pass closer
        // to them than the phase of Δ can be tracked).
        let mut xs = vec![z_left];
        for w in members.windows(2) {
            let (a, b) = (w[0].lambda.re, w[1].lambda.re);
            if b - a > CLUSTER_GAP * a.abs().max(b.abs()) {
                xs.push(0.5 * (a + b));
            }
        }
        xs.push(z_right);
        for &x in extra {
            if x > z_left && x < z_right && !members.iter().any(|r| (r.lambda.re - x).abs() <= 1e-6 * x.abs()) {
                xs.push(x);
            }
        }
        xs.sort_by(f64::total_cmp);
        xs.dedup();
        let boxes = xs.len() - 1;
        // Each sub-box is counted on a strip of the height its roots need (a tenth of the
        // widest of it and its neighbours, above its complex roots; a tenth of the mean
        // width of the sub-boxes, unless that is more than a tenth of `|λ|` at the sub-box's
        // right end: a strip as tall as the spectrum's top needs over the roots near
        // `λ = 0` passes where `Δ` has lost the precision to count them), and the rest of the
        // provable region as caps over runs of sub-boxes whose strips are lower than it
        // (`count_staircase`), each run as high as the region at its right end
        // (`height_bound` grows with `Re λ`), the next run once that height has grown
        // 16-fold (each run costs two sides and a top); where a cap once held zeros, every
        // sub-box is counted at the region's full height at its right end.
        let widths: Vec<f64> = xs.windows(2).map(|w| w[1] - w[0]).collect();
        let mean_strip = 0.1 * (z_right - z_roots) / (boxes as f64 + 1.0);
        let mut strips: Vec<f64> = (0..boxes)
            .map(|i| {
                let local = widths[i]
                    .max(if i > 0 { widths[i - 1] } else { 0.0 })
                    .max(widths.get(i + 1).copied().unwrap_or(0.0));
                let top = members
                    .iter()
                    .filter(|r| in_box_of(&xs, i, r))
                    .map(|r| r.lambda.im.abs())
                    .fold(0.0, f64::max);
                (0.1 * local).max(1.25 * top).max(mean_strip.min(0.1 * xs[i + 1].abs()))
            })
            .collect();
        let bound: Vec<f64> = xs[1..].iter().map(|&x| self.height_bound(x)).collect();
        let mut caps: Vec<(usize, usize, f64)> = Vec::new();
        if full_height {
            for (s, &b) in strips.iter_mut().zip(&bound) {
                *s = s.max(b);
            }
        } else {
            // Runs of sub-boxes whose strips are below the region's height, each ending
            // where that height has grown 16-fold.
            let mut a = 0;
            while a < boxes {
                if strips[a] >= bound[a] {
                    a += 1;
                    continue;
                }
                let mut b = a;
                while b + 1 < boxes && strips[b + 1] < bound[b + 1] && bound[b + 1] <= 16.0 * bound[a] {
                    b += 1;
                }
                caps.push((a, b, bound[b]));
                a = b + 1;
            }
        }
        let height = caps
            .iter()
            .map(|c| c.2)
            .chain(strips.iter().copied())
            .fold(0.0, f64::max);
        Layout {
            xs,
            strips,
            caps,
            bound,
            height,
        }
    }
}
