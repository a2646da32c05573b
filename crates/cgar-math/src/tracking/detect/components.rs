//! 4-connected components of the dark runs, by union–find over the runs.

/// A horizontal run of dark pixels x0..=x1 in row y, with its union-find parent.
#[derive(Debug, Clone, Copy)]
pub(super) struct Run {
    /// The row.
    pub(super) y: u32,
    /// The first dark column.
    pub(super) x0: u32,
    /// The last dark column.
    pub(super) x1: u32,
    /// The union–find parent, a run index.
    pub(super) parent: usize,
}

impl Run {
    /// A run that is its own component; `index` is its place in the run list.
    pub(super) fn new(y: u32, x0: u32, x1: u32, index: usize) -> Self {
        Self {
            y,
            x0,
            x1,
            parent: index,
        }
    }
}

fn find(runs: &mut [Run], mut i: usize) -> usize {
    while runs[i].parent != i {
        let grand = runs[runs[i].parent].parent;
        runs[i].parent = grand; // path halving
        i = grand;
    }
    i
}

fn union(runs: &mut [Run], a: usize, b: usize) {
    let (ra, rb) = (find(runs, a), find(runs, b));
    // the smaller index is the root: a component's root is its first run in scan order (for
    // runs already joined both are the same root, and this sets its parent to itself)
    runs[ra.max(rb)].parent = ra.min(rb);
}

/// Joins every run to the runs of the row above that it overlaps (shares a column with):
/// afterwards each run's root is the first run, in scan order, of its 4-connected component.
/// `row_start` is [`dark_runs`](super::threshold::dark_runs)'s.
pub(super) fn connect_runs(runs: &mut [Run], row_start: &[usize]) {
    let h = row_start.len() - 1;
    for y in 1..h {
        let (above, here) = (
            row_start[y - 1]..row_start[y],
            row_start[y]..row_start[y + 1],
        );
        let mut j = above.start;
        for i in here {
            while j < above.end && runs[j].x1 < runs[i].x0 {
                j += 1;
            }
            let mut k = j;
            while k < above.end && runs[k].x0 <= runs[i].x1 {
                union(runs, i, k);
                k += 1;
            }
        }
    }
}

/// `(root, run)` for every run, grouped by component: the components in the scan order of
/// their first pixel, each one's runs in row order (a counting sort by root, which is a run
/// index, so this is linear).
pub(super) fn runs_by_component(runs: &mut [Run]) -> Vec<(usize, usize)> {
    let n = runs.len();
    let roots: Vec<usize> = (0..n).map(|i| find(runs, i)).collect();
    let mut start = vec![0usize; n + 1];
    for &root in &roots {
        start[root + 1] += 1;
    }
    for i in 0..n {
        start[i + 1] += start[i];
    }
    let mut order = vec![(0usize, 0usize); n];
    for (i, &root) in roots.iter().enumerate() {
        order[start[root]] = (root, i);
        start[root] += 1;
    }
    order
}
