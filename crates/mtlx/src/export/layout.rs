//! A layered (Sugiyama-style) layout of a [`Diagram`], with nodegraphs as
//! boxes around their contents.
//!
//! 1. **Layers.** Cycles (only in broken documents) are broken by
//!    reversing the back edges of a depth-first search. Each sink (a root)
//!    takes the layer its longest path from a source gives, so an output
//!    sits right after its node; every other node then moves as late as the
//!    nodes it feeds allow, so an interface input sits right before the
//!    node bound to it.
//! 2. **Dummies.** An edge that spans several layers gets a dummy item in
//!    each layer between, in the innermost nodegraph holding both ends, so
//!    that it is routed through a slot of its own and never through a box.
//! 3. **Order.** Items and nodegraph boxes are *blocks*: the children of a
//!    nodegraph (or of the document) are kept in one order, shared by every
//!    layer, so that a box's contents stay together. Each sweep places the
//!    blocks, takes each item's barycentre (the mean position of its
//!    neighbours), gives a box the mean of its items', and sorts siblings by
//!    it.
//! 4. **Coordinates.** Blocks are packed in order against a per-layer
//!    skyline: a block starts after whatever is already in any of its
//!    layers, or further on if its barycentre asks for it (which aligns
//!    chains). A box is a rectangle over all its layers, so boxes and nodes
//!    never overlap. Gaps between layers leave room for the boxes' borders
//!    and labels.
//! 5. **Edges.** Each edge leaves its upstream node from the middle of its
//!    downstream side, runs through its dummies, and arrives at a port of
//!    its own on the node it feeds: ports are spread along the node's
//!    upstream side in the order the edges come in, so they do not cross
//!    there.
//!
//! Everything is computed along two abstract axes, *u* (within a layer) and
//! *v* (across layers), then mapped to the screen for the direction asked.
//! Each step is linear or `n log n` in the diagram's size, times a fixed
//! number of sweeps.

use super::Direction;
use super::model::Diagram;

/// A point on the screen.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct Point {
    /// Left to right.
    pub x: f64,
    /// Top to bottom.
    pub y: f64,
}

/// A rectangle on the screen.
#[derive(Copy, Clone, Debug, PartialEq, Default)]
pub struct Rect {
    /// Left.
    pub x: f64,
    /// Top.
    pub y: f64,
    /// Width.
    pub w: f64,
    /// Height.
    pub h: f64,
}

/// Distances used by the layout, in screen units.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct Spacing {
    /// Between neighbours in a layer.
    pub node_gap: f64,
    /// Between layers.
    pub layer_gap: f64,
    /// Between a box's border and its contents.
    pub cluster_pad: f64,
    /// Room for a box's label, above its contents.
    pub cluster_label: f64,
    /// The width of an edge's slot in a layer it passes through.
    pub dummy_width: f64,
    /// Around the whole drawing.
    pub margin: f64,
}

impl Default for Spacing {
    fn default() -> Self {
        Spacing {
            node_gap: 24.0,
            layer_gap: 56.0,
            cluster_pad: 12.0,
            cluster_label: 22.0,
            dummy_width: 10.0,
            margin: 16.0,
        }
    }
}

/// Where everything goes.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Layout {
    /// By node index.
    pub nodes: Vec<Rect>,
    /// By cluster index.
    pub clusters: Vec<Rect>,
    /// By edge index: the edge's polyline, upstream end first. The last
    /// point is on the downstream node's border, at the edge's port.
    pub edges: Vec<Vec<Point>>,
    /// The size of the drawing.
    pub width: f64,
    /// The size of the drawing.
    pub height: f64,
}

const SWEEPS: usize = 8;

#[derive(Clone, Debug)]
struct Item {
    layer: usize,
    cluster: Option<usize>,
    u_ext: f64,
    v_ext: f64,
    neighbours: Vec<usize>,
}

#[derive(Copy, Clone, Debug, PartialEq)]
enum Block {
    Item(usize),
    Cluster(usize),
}

/// Padding of a box on each side, in abstract axes.
#[derive(Copy, Clone, Debug)]
struct Pads {
    u_start: f64,
    u_end: f64,
    v_start: f64,
    v_end: f64,
}

/// Lays `diagram` out. `sizes` are each node's (width, height) on screen.
pub fn layout(diagram: &Diagram, sizes: &[(f64, f64)], direction: Direction, spacing: Spacing) -> Layout {
    let n = diagram.nodes.len();
    let horizontal = direction.is_horizontal();
    let pad = spacing.cluster_pad;
    let label = spacing.cluster_label + pad;
    // The label sits at the screen top of a box: v's start for TD, v's end
    // for BT, u's start for LR and RL.
    let pads = match direction {
        Direction::TD => Pads { u_start: pad, u_end: pad, v_start: label, v_end: pad },
        Direction::BT => Pads { u_start: pad, u_end: pad, v_start: pad, v_end: label },
        Direction::LR | Direction::RL => Pads { u_start: label, u_end: pad, v_start: pad, v_end: pad },
    };

    // 1. Layers.
    let edges: Vec<(usize, usize)> = diagram.edges.iter().map(|e| (e.from, e.to)).collect();
    let reversed = back_edges(n, &edges);
    let oriented: Vec<(usize, usize)> =
        edges.iter().zip(&reversed).map(|(&(a, b), &r)| if r { (b, a) } else { (a, b) }).collect();
    let layers = assign_layers(n, &oriented);
    let layer_count = layers.iter().copied().max().map_or(0, |m| m + 1);

    // 2. Items: nodes, then dummies.
    let mut items: Vec<Item> = (0..n)
        .map(|i| {
            let (w, h) = sizes.get(i).copied().unwrap_or((40.0, 20.0));
            let (u_ext, v_ext) = if horizontal { (h, w) } else { (w, h) };
            Item { layer: layers[i], cluster: diagram.nodes[i].cluster, u_ext, v_ext, neighbours: Vec::new() }
        })
        .collect();
    let mut chains: Vec<Vec<usize>> = Vec::with_capacity(oriented.len());
    for &(a, b) in &oriented {
        let mut chain = vec![a];
        if a != b {
            let cluster = common_cluster(diagram, items[a].cluster, items[b].cluster);
            for layer in items[a].layer + 1..items[b].layer {
                items.push(Item { layer, cluster, u_ext: spacing.dummy_width, v_ext: 0.0, neighbours: Vec::new() });
                chain.push(items.len() - 1);
            }
            chain.push(b);
        }
        for pair in chain.windows(2) {
            items[pair[0]].neighbours.push(pair[1]);
            items[pair[1]].neighbours.push(pair[0]);
        }
        chains.push(chain);
    }

    // 3. Blocks and their order.
    let top = diagram.clusters.len();
    let mut children: Vec<Vec<Block>> = vec![Vec::new(); top + 1];
    let mut placed = vec![false; top];
    for (i, item) in items.iter().enumerate() {
        attach(diagram, &mut children, &mut placed, item.cluster, Block::Item(i));
    }
    let span = cluster_spans(diagram, &items, &children);

    let mut packer = Packer {
        items: &items,
        parents: diagram.clusters.iter().map(|c| c.parent).collect(),
        children,
        span: &span,
        layer_count,
        gap: spacing.node_gap,
        pads,
        hint: vec![f64::NEG_INFINITY; items.len()],
        u: vec![0.0; items.len()],
        cluster_u: vec![(0.0, 0.0); top],
        mirror: false,
    };
    packer.pack();
    for _ in 0..SWEEPS {
        let bary = packer.barycentres();
        let keys = cluster_keys(diagram, &items, &bary);
        for list in &mut packer.children {
            list.sort_by(|x, y| key(x, &bary, &keys).total_cmp(&key(y, &bary, &keys)));
        }
        packer.pack_balanced(&bary);
    }
    let u = packer.u;
    let cluster_u = packer.cluster_u;

    // 4. Across layers.
    let mut thickness = vec![0.0f64; layer_count];
    for item in &items {
        thickness[item.layer] = thickness[item.layer].max(item.v_ext);
    }
    let (start_depth, end_depth) = border_depths(diagram, &span);
    let mut before = vec![0.0f64; layer_count + 1];
    for (c, s) in span.iter().enumerate() {
        if let Some((lo, hi)) = *s {
            before[lo] = before[lo].max(start_depth[c] as f64 * pads.v_start);
            before[hi + 1] = before[hi + 1].max(end_depth[c] as f64 * pads.v_end);
        }
    }
    let mut layer_top = vec![0.0f64; layer_count];
    let mut v = 0.0;
    for l in 0..layer_count {
        v += before[l];
        if l > 0 {
            v += spacing.layer_gap;
        }
        layer_top[l] = v;
        v += thickness[l];
    }
    let v_total = v + before[layer_count];

    // Abstract rectangles (u, v, u_ext, v_ext).
    let item_rect = |i: usize| {
        let it = &items[i];
        let v = layer_top[it.layer] + (thickness[it.layer] - it.v_ext) / 2.0;
        (u[i], v, it.u_ext, it.v_ext)
    };
    let mut cluster_rects = vec![(0.0, 0.0, 0.0, 0.0); top];
    for c in 0..top {
        if let Some((lo, hi)) = span[c] {
            let v0 = layer_top[lo] - start_depth[c] as f64 * pads.v_start;
            let v1 = layer_top[hi] + thickness[hi] + end_depth[c] as f64 * pads.v_end;
            let (u0, u1) = cluster_u[c];
            cluster_rects[c] = (u0, v0, u1 - u0, v1 - v0);
        }
    }
    let drawn_clusters = || cluster_rects.iter().zip(&span).filter(|(_, s)| s.is_some()).map(|(r, _)| r);
    let u_min = u.iter().copied().chain(drawn_clusters().map(|r| r.0)).fold(f64::INFINITY, f64::min);
    let u_min = if u_min.is_finite() { u_min } else { 0.0 };
    let u_max = u
        .iter()
        .zip(&items)
        .map(|(u, it)| u + it.u_ext)
        .chain(drawn_clusters().map(|r| r.0 + r.2))
        .fold(0.0f64, f64::max);
    let u_total = u_max - u_min;
    let m = spacing.margin;
    let (width, height) =
        if horizontal { (v_total + 2.0 * m, u_total + 2.0 * m) } else { (u_total + 2.0 * m, v_total + 2.0 * m) };
    let to_screen = |r: (f64, f64, f64, f64)| -> Rect {
        let (u, v, ue, ve) = (r.0 - u_min, r.1, r.2, r.3);
        match direction {
            Direction::TD => Rect { x: m + u, y: m + v, w: ue, h: ve },
            Direction::BT => Rect { x: m + u, y: m + v_total - v - ve, w: ue, h: ve },
            Direction::LR => Rect { x: m + v, y: m + u, w: ve, h: ue },
            Direction::RL => Rect { x: m + v_total - v - ve, y: m + u, w: ve, h: ue },
        }
    };
    let point = |u: f64, v: f64| -> Point {
        let r = to_screen((u, v, 0.0, 0.0));
        Point { x: r.x, y: r.y }
    };

    // 5. Edges.
    let mut incoming: Vec<Vec<usize>> = vec![Vec::new(); n];
    for (e, chain) in chains.iter().enumerate() {
        if !reversed[e] && chain.len() > 1 {
            incoming[chain[chain.len() - 1]].push(e);
        }
    }
    let mut port_u = vec![0.0f64; chains.len()];
    for (node, list) in incoming.iter_mut().enumerate() {
        let before_last = |e: &usize| {
            let c = &chains[*e];
            let p = c[c.len() - 2];
            u[p] + items[p].u_ext / 2.0
        };
        list.sort_by(|a, b| before_last(a).total_cmp(&before_last(b)));
        let k = list.len() as f64;
        for (j, &e) in list.iter().enumerate() {
            port_u[e] = u[node] + items[node].u_ext * (j as f64 + 1.0) / (k + 1.0);
        }
    }
    let routes: Vec<Vec<Point>> = chains
        .iter()
        .enumerate()
        .map(|(e, chain)| {
            let mut pts = Vec::with_capacity(chain.len() * 2);
            if chain.len() < 2 {
                let (u0, v0, ue, ve) = item_rect(chain[0]);
                pts.push(point(u0 + ue, v0 + ve / 2.0));
                pts.push(point(u0 + ue + 12.0, v0 - 8.0));
                pts.push(point(u0 + ue, v0));
                return pts;
            }
            let first = chain[0];
            let (u0, v0, ue, ve) = item_rect(first);
            pts.push(point(u0 + ue / 2.0, v0 + ve));
            for &d in &chain[1..chain.len() - 1] {
                let l = items[d].layer;
                let uc = u[d] + items[d].u_ext / 2.0;
                pts.push(point(uc, layer_top[l]));
                pts.push(point(uc, layer_top[l] + thickness[l]));
            }
            let last = chain[chain.len() - 1];
            let (u1, v1, ue1, _) = item_rect(last);
            let arrive = if reversed[e] { u1 + ue1 / 2.0 } else { port_u[e] };
            pts.push(point(arrive, v1));
            if reversed[e] {
                pts.reverse();
            }
            pts
        })
        .collect();

    Layout {
        nodes: (0..n).map(|i| to_screen(item_rect(i))).collect(),
        clusters: cluster_rects.into_iter().map(to_screen).collect(),
        edges: routes,
        width,
        height,
    }
}

/// Which edges a depth-first search finds going back (to close a cycle).
fn back_edges(n: usize, edges: &[(usize, usize)]) -> Vec<bool> {
    let mut out_edges: Vec<Vec<usize>> = vec![Vec::new(); n];
    for (e, &(a, _)) in edges.iter().enumerate() {
        out_edges[a].push(e);
    }
    // 0 unseen, 1 on the stack, 2 done.
    let mut state = vec![0u8; n];
    let mut back = vec![false; edges.len()];
    for start in 0..n {
        if state[start] != 0 {
            continue;
        }
        let mut stack = vec![(start, 0usize)];
        state[start] = 1;
        while let Some(&mut (v, ref mut next)) = stack.last_mut() {
            if let Some(&e) = out_edges[v].get(*next) {
                *next += 1;
                let w = edges[e].1;
                match state[w] {
                    0 => {
                        state[w] = 1;
                        stack.push((w, 0));
                    }
                    1 => back[e] = true,
                    _ => {}
                }
            } else {
                state[v] = 2;
                stack.pop();
            }
        }
    }
    back
}

/// Layers: each sink as early as its longest path from a source allows
/// (an output right after its node), then every other node as late as what
/// it feeds allows (an interface input right before its node). Edges then
/// span as few layers as this simple scheme gives, and a long chain with
/// many roots does not stretch every root's edge to the last layer.
fn assign_layers(n: usize, edges: &[(usize, usize)]) -> Vec<usize> {
    let mut out_edges: Vec<Vec<usize>> = vec![Vec::new(); n];
    let mut indegree = vec![0usize; n];
    for &(a, b) in edges {
        if a != b {
            out_edges[a].push(b);
            indegree[b] += 1;
        }
    }
    let mut order: Vec<usize> = (0..n).filter(|&v| indegree[v] == 0).collect();
    let mut i = 0;
    while i < order.len() {
        let v = order[i];
        i += 1;
        for &w in &out_edges[v] {
            indegree[w] -= 1;
            if indegree[w] == 0 {
                order.push(w);
            }
        }
    }
    let mut layer = vec![0usize; n];
    for &v in &order {
        for &w in &out_edges[v] {
            layer[w] = layer[w].max(layer[v] + 1);
        }
    }
    for &v in order.iter().rev() {
        if let Some(latest) = out_edges[v].iter().map(|&w| layer[w]).min() {
            layer[v] = latest.saturating_sub(1).max(layer[v]);
        }
    }
    layer
}

fn ancestors(diagram: &Diagram, c: Option<usize>) -> Vec<usize> {
    let mut out = Vec::new();
    let mut cur = c;
    while let Some(k) = cur {
        out.push(k);
        cur = diagram.clusters[k].parent;
    }
    out
}

/// The innermost cluster holding both `a` and `b`.
fn common_cluster(diagram: &Diagram, a: Option<usize>, b: Option<usize>) -> Option<usize> {
    let mut pa = ancestors(diagram, a);
    let mut pb = ancestors(diagram, b);
    pa.reverse();
    pb.reverse();
    pa.iter().zip(&pb).take_while(|(x, y)| x == y).last().map(|(x, _)| *x)
}

/// Adds `block` to the children of `cluster`, adding each cluster to its
/// parent's children on first use.
fn attach(diagram: &Diagram, children: &mut [Vec<Block>], placed: &mut [bool], cluster: Option<usize>, block: Block) {
    let top = diagram.clusters.len();
    let mut block = block;
    let mut cluster = cluster;
    loop {
        children[cluster.unwrap_or(top)].push(block);
        match cluster {
            Some(c) if !placed[c] => {
                placed[c] = true;
                block = Block::Cluster(c);
                cluster = diagram.clusters[c].parent;
            }
            _ => break,
        }
    }
}

/// Each cluster's first and last layer (`None` for an empty one).
fn cluster_spans(diagram: &Diagram, items: &[Item], children: &[Vec<Block>]) -> Vec<Option<(usize, usize)>> {
    let mut span: Vec<Option<(usize, usize)>> = vec![None; diagram.clusters.len()];
    // Clusters come before the ones they hold, so the reverse visits
    // children first.
    for c in (0..diagram.clusters.len()).rev() {
        let mut s: Option<(usize, usize)> = None;
        for b in &children[c] {
            let t = match *b {
                Block::Item(i) => Some((items[i].layer, items[i].layer)),
                Block::Cluster(k) => span[k],
            };
            if let Some((lo, hi)) = t {
                s = Some(s.map_or((lo, hi), |(a, z)| (a.min(lo), z.max(hi))));
            }
        }
        span[c] = s;
    }
    span
}

/// For each cluster, how many nested borders start (end) at its first
/// (last) layer, itself included.
fn border_depths(diagram: &Diagram, span: &[Option<(usize, usize)>]) -> (Vec<usize>, Vec<usize>) {
    let k = diagram.clusters.len();
    let mut start = vec![1usize; k];
    let mut end = vec![1usize; k];
    for c in (0..k).rev() {
        let (Some(p), Some((lo, hi))) = (diagram.clusters[c].parent, span[c]) else { continue };
        if let Some((plo, phi)) = span[p] {
            if plo == lo {
                start[p] = start[p].max(start[c] + 1);
            }
            if phi == hi {
                end[p] = end[p].max(end[c] + 1);
            }
        }
    }
    (start, end)
}

fn cluster_keys(diagram: &Diagram, items: &[Item], bary: &[f64]) -> Vec<f64> {
    let k = diagram.clusters.len();
    let mut sum = vec![0.0f64; k];
    let mut count = vec![0usize; k];
    for (i, it) in items.iter().enumerate() {
        let mut cur = it.cluster;
        while let Some(c) = cur {
            sum[c] += bary[i];
            count[c] += 1;
            cur = diagram.clusters[c].parent;
        }
    }
    sum.iter().zip(&count).map(|(s, &n)| if n == 0 { 0.0 } else { s / n as f64 }).collect()
}

/// Where nothing constrains a block, it starts at 0.
fn finite(u: f64) -> f64 {
    if u.is_finite() { u } else { 0.0 }
}

fn key(b: &Block, bary: &[f64], keys: &[f64]) -> f64 {
    match *b {
        Block::Item(i) => bary[i],
        Block::Cluster(c) => keys[c],
    }
}

struct Packer<'a> {
    items: &'a [Item],
    parents: Vec<Option<usize>>,
    children: Vec<Vec<Block>>,
    span: &'a [Option<(usize, usize)>],
    layer_count: usize,
    gap: f64,
    pads: Pads,
    /// Where each item would like to start.
    hint: Vec<f64>,
    /// Where each item starts.
    u: Vec<f64>,
    /// Where each cluster's box starts and ends.
    cluster_u: Vec<(f64, f64)>,
    /// Packing from the other end: children in reverse order, coordinates
    /// negated (see [`Packer::pack_balanced`]).
    mirror: bool,
}

impl Packer<'_> {
    /// The mean of a packing that pulls each block right towards its
    /// barycentre and one that pulls it left (the same packing, mirrored).
    /// Both keep every block's order and gaps, which are linear
    /// constraints, so their mean keeps them too; and it centres chains
    /// between the two pulls instead of leaving them all on one side.
    fn pack_balanced(&mut self, bary: &[f64]) {
        self.hint = bary.iter().zip(self.items).map(|(b, it)| b - it.u_ext / 2.0).collect();
        self.pack();
        let (right_u, right_c) = (self.u.clone(), self.cluster_u.clone());
        self.hint = bary.iter().zip(self.items).map(|(b, it)| -(b + it.u_ext / 2.0)).collect();
        self.mirror = true;
        self.pack();
        self.mirror = false;
        for (i, it) in self.items.iter().enumerate() {
            let left = -self.u[i] - it.u_ext;
            self.u[i] = (right_u[i] + left) / 2.0;
        }
        for (c, cu) in self.cluster_u.iter_mut().enumerate() {
            let (start, end) = (-cu.1, -cu.0);
            *cu = ((right_c[c].0 + start) / 2.0, (right_c[c].1 + end) / 2.0);
        }
    }

    /// Places every block (see the module docs, step 4).
    fn pack(&mut self) {
        let mut cluster_hint = vec![f64::INFINITY; self.parents.len()];
        for (i, it) in self.items.iter().enumerate() {
            let mut cur = it.cluster;
            while let Some(c) = cur {
                cluster_hint[c] = cluster_hint[c].min(self.hint[i]);
                cur = self.parents[c];
            }
        }
        let mut skyline = vec![f64::NEG_INFINITY; self.layer_count];
        self.pack_children(self.parents.len(), &mut skyline, 0, f64::NEG_INFINITY, &cluster_hint);
    }

    fn after(&self, edge: f64) -> f64 {
        if edge == f64::NEG_INFINITY { edge } else { edge + self.gap }
    }

    /// Packs the children of `list` against `skyline`, the right edge so
    /// far of each layer from `base` on (a box's skyline covers only its
    /// own layers, which keeps packing linear in the drawing's size).
    fn pack_children(&mut self, list: usize, skyline: &mut [f64], base: usize, floor: f64, cluster_hint: &[f64]) {
        let (pad_start, pad_end) =
            if self.mirror { (self.pads.u_end, self.pads.u_start) } else { (self.pads.u_start, self.pads.u_end) };
        let count = self.children[list].len();
        for k in 0..count {
            let k = if self.mirror { count - 1 - k } else { k };
            match self.children[list][k] {
                Block::Item(i) => {
                    let l = self.items[i].layer - base;
                    let start = finite(self.after(skyline[l]).max(floor).max(self.hint[i]));
                    self.u[i] = start;
                    skyline[l] = start + self.items[i].u_ext;
                }
                Block::Cluster(c) => {
                    let Some((lo, hi)) = self.span[c] else { continue };
                    let mut start = floor.max(cluster_hint[c] - pad_start);
                    for edge in &skyline[lo - base..=hi - base] {
                        start = start.max(self.after(*edge));
                    }
                    let start = finite(start);
                    let inner_floor = start + pad_start;
                    let mut inner = vec![f64::NEG_INFINITY; hi - lo + 1];
                    self.pack_children(c, &mut inner, lo, inner_floor, cluster_hint);
                    let right = inner.iter().copied().fold(inner_floor, f64::max) + pad_end;
                    self.cluster_u[c] = (start, right);
                    for edge in &mut skyline[lo - base..=hi - base] {
                        *edge = right;
                    }
                }
            }
        }
    }

    /// Each item's barycentre: the mean centre of its neighbours, or its
    /// own centre when it has none.
    fn barycentres(&self) -> Vec<f64> {
        let centre = |i: usize| self.u[i] + self.items[i].u_ext / 2.0;
        self.items
            .iter()
            .enumerate()
            .map(|(i, it)| {
                if it.neighbours.is_empty() {
                    centre(i)
                } else {
                    it.neighbours.iter().map(|&j| centre(j)).sum::<f64>() / it.neighbours.len() as f64
                }
            })
            .collect()
    }
}
