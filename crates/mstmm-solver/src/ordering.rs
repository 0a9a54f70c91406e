//! The fill-reducing column order of the sparse LU ([`SparseDetWorkspace`](crate::SparseDetWorkspace)):
//! a structural simulation of the factorisation, greedily the column held by the fewest rows.

#[cfg(doc)]
use crate::SparseDetWorkspace;

/// A column order for [`SparseDetWorkspace::set_column_order`] that keeps the sparse LU of the
/// `n × n` pattern of `triplets` (positions only; values are ignored) cheap: greedily, the
/// column held by the fewest remaining rows next (ties: the lowest index), the rows holding it
/// then merged into one pattern, as an elimination step with that column does (a structural
/// simulation of the factorisation, the pivot row being the shortest). On the booster's stacked
/// matrix it takes the LU from about 8 rows per step to 3 and its multiply-adds 3.5 times
/// down (measured in a simulation of the value-based pivoting; `docs/performance.md`).
pub fn column_order<T: Copy>(n: usize, triplets: &[(usize, usize, T)]) -> Vec<usize> {
    let n_rows = triplets.iter().map(|t| t.0 + 1).max().unwrap_or(0);
    let mut rows: Vec<Vec<usize>> = vec![Vec::new(); n_rows];
    for &(r, c, _) in triplets {
        rows[r].push(c);
    }
    for row in &mut rows {
        row.sort_unstable();
        row.dedup();
    }
    let mut holders: Vec<Vec<usize>> = vec![Vec::new(); n];
    let mut count = vec![0usize; n];
    for (r, row) in rows.iter().enumerate() {
        for &c in row {
            holders[c].push(r);
            count[c] += 1;
        }
    }
    let mut alive = vec![true; n_rows];
    let mut done = vec![false; n];
    let mut order = Vec::with_capacity(n);
    let mut rs: Vec<usize> = Vec::new();
    let mut union: Vec<usize> = Vec::new();
    // The counts of `union`'s columns before the step.
    let mut before: Vec<usize> = Vec::new();
    // The columns not yet ordered by (count, index), smallest first.
    let mut queue = CountQueue::new(n);
    for (c, &k) in count.iter().enumerate() {
        queue.insert(c, k);
    }
    for _ in 0..n {
        let Some(c) = queue.pop() else {
            break;
        };
        done[c] = true;
        order.push(c);
        rs.clear();
        rs.extend(
            holders[c]
                .iter()
                .copied()
                .filter(|&r| alive[r] && rows[r].binary_search(&c).is_ok()),
        );
        rs.sort_unstable();
        rs.dedup();
        holders[c].clear();
        let Some(&p) = rs.iter().min_by_key(|&&r| (rows[r].len(), r)) else {
            continue;
        };
        union.clear();
        for &r in &rs {
            union.extend(rows[r].iter().copied().filter(|&x| x != c));
        }
        union.sort_unstable();
        union.dedup();
        before.clear();
        before.extend(union.iter().map(|&x| count[x]));
        for &r in &rs {
            for &x in &rows[r] {
                count[x] -= 1;
            }
            if r == p {
                alive[r] = false;
                rows[r].clear();
                continue;
            }
            // The row's new pattern; it is listed as a holder of the columns it did not hold
            // (its old pattern is sorted), so that the holders' lists do not grow with
            // repeats.
            let old = std::mem::take(&mut rows[r]);
            for &x in &union {
                count[x] += 1;
                if old.binary_search(&x).is_err() {
                    holders[x].push(r);
                }
            }
            rows[r] = old;
            rows[r].clear();
            rows[r].extend_from_slice(&union);
        }
        for (&x, &k) in union.iter().zip(&before) {
            if !done[x] && count[x] != k {
                queue.remove(x, k);
                queue.insert(x, count[x]);
            }
        }
    }
    // Columns no row holds (a structurally singular pattern) close the order.
    order.extend((0..n).filter(|&c| !done[c]));
    order
}

/// The columns not yet ordered by [`column_order`], by (count of rows holding them, index):
/// one bitset of columns per count, so that the smallest count's lowest index is found by a
/// scan of a few words and a count's change is two bit operations.
struct CountQueue {
    /// Words per bitset.
    words: usize,
    /// Per count: the bitset of its columns.
    sets: Vec<Vec<u64>>,
    /// Per count: how many columns it holds.
    sizes: Vec<usize>,
    /// No count below this holds a column.
    lowest: usize,
}

impl CountQueue {
    fn new(n: usize) -> Self {
        Self {
            words: n.div_ceil(64),
            sets: Vec::new(),
            sizes: Vec::new(),
            lowest: 0,
        }
    }

    /// Adds column `c` with count `k`.
    fn insert(&mut self, c: usize, k: usize) {
        while self.sets.len() <= k {
            self.sets.push(vec![0; self.words]);
            self.sizes.push(0);
        }
        self.sets[k][c / 64] |= 1 << (c % 64);
        self.sizes[k] += 1;
        self.lowest = self.lowest.min(k);
    }

    /// Removes column `c`, held with count `k`.
    fn remove(&mut self, c: usize, k: usize) {
        self.sets[k][c / 64] &= !(1 << (c % 64));
        self.sizes[k] -= 1;
    }

    /// Takes out the column of the smallest count (the lowest index among equals).
    fn pop(&mut self) -> Option<usize> {
        while self.sizes.get(self.lowest).is_some_and(|&s| s == 0) {
            self.lowest += 1;
        }
        let k = self.lowest;
        let set = self.sets.get(k)?;
        let w = set.iter().position(|&w| w != 0)?;
        let c = w * 64 + set[w].trailing_zeros() as usize;
        self.remove(c, k);
        Some(c)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::det::tests::random_sparse;

    /// The greedy order of [`column_order`] computed the plain way: a binary heap of
    /// `(count, index)` with stale entries skipped, and the counts recounted from the rows'
    /// patterns at every step.
    fn column_order_by_heap(n: usize, triplets: &[(usize, usize, f64)]) -> Vec<usize> {
        use std::cmp::Reverse;
        use std::collections::{BTreeSet, BinaryHeap};
        let n_rows = triplets.iter().map(|t| t.0 + 1).max().unwrap_or(0);
        let mut rows: Vec<BTreeSet<usize>> = vec![BTreeSet::new(); n_rows];
        for &(r, c, _) in triplets {
            rows[r].insert(c);
        }
        let counts = |rows: &[BTreeSet<usize>]| {
            let mut k = vec![0usize; n];
            rows.iter().flatten().for_each(|&c| k[c] += 1);
            k
        };
        let mut count = counts(&rows);
        let mut done = vec![false; n];
        let mut queue: BinaryHeap<Reverse<(usize, usize)>> = (0..n).map(|c| Reverse((count[c], c))).collect();
        let mut order = Vec::new();
        while let Some(Reverse((k, c))) = queue.pop() {
            if done[c] || count[c] != k {
                continue;
            }
            done[c] = true;
            order.push(c);
            let holding: Vec<usize> = (0..n_rows).filter(|&r| rows[r].contains(&c)).collect();
            // The pivot: the shortest row holding `c` (the lowest index among equals).
            let Some(&p) = holding.iter().min_by_key(|&&r| (rows[r].len(), r)) else {
                continue;
            };
            let union: BTreeSet<usize> = holding
                .iter()
                .flat_map(|&r| rows[r].iter().copied())
                .filter(|&x| x != c)
                .collect();
            for &r in &holding {
                rows[r] = if r == p { BTreeSet::new() } else { union.clone() };
            }
            count = counts(&rows);
            for &x in &union {
                queue.push(Reverse((count[x], x)));
            }
        }
        order.extend((0..n).filter(|&c| !done[c]));
        order
    }

    #[test]
    fn column_order_is_the_plain_greedy_order() {
        let mut rng = fastrand::Rng::with_seed(41);
        for case in 0..200 {
            let n = rng.usize(1..=60);
            let mut t = random_sparse(&mut rng, n);
            // Some rows and columns left empty (a structurally singular pattern), some repeats.
            if case % 5 == 0 {
                let gone = rng.usize(0..n);
                t.retain(|e| e.0 != gone && e.1 != gone);
            }
            if case % 7 == 0 && !t.is_empty() {
                let e = t[rng.usize(0..t.len())];
                t.push(e);
            }
            let order = column_order(n, &t);
            assert_eq!(order, column_order_by_heap(n, &t), "case {case}, n = {n}");
            let mut sorted = order.clone();
            sorted.sort_unstable();
            assert_eq!(sorted, (0..n).collect::<Vec<_>>(), "case {case}: not a permutation");
        }
    }
}
