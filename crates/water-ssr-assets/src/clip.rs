//! The water clip of a loaded model: the cap that keeps water out of an open hull
//! ([`water_ssr::Scene::water_clip`], `docs/method.md`, "Water clip").
//!
//! The automatic cap ([`auto_cap`]) is the hull's own cross-section just below the lowest
//! point of its opening. The opening is found from the mesh's boundary edges (edges of one
//! triangle only, on positions welded to a grid, since glTF splits vertices at every seam):
//! a connected run of them wholly above the waterline is an opening that water could be seen
//! through. The mesh is sliced by the horizontal plane just below that opening's lowest
//! point, the slice's segments are chained into closed loops, and of those the outermost that
//! surround the opening are kept (a double-walled hull gives an outer and an inner loop, a
//! mast or a seat loops inside: only the outer is kept) and triangulated. A hull modelled as
//! a closed solid (its walls' thickness joined at the gunwale) has no open edge: its inside is
//! found as an inner loop of the cross-section just above the water, and capped just below the
//! highest height at which the hull's outer loop still surrounds it ([`cavity_caps`]).
//!
//! Why that height works: a line of sight from above into the hull that reaches water below
//! the cap's height crosses the cap's plane inside the hull's cross-section there, that is on
//! the cap, so the water behind it is clipped; anything outside the hull is outside the
//! cross-section and untouched. Any height between the highest water inside the hull and the
//! rim would do; just below the rim keeps the most water out when waves lift it inside.

use std::collections::HashMap;
use std::fmt;
use std::path::PathBuf;

use glam::{Vec2, Vec3};
use water_ssr::{Mesh, Vertex};

/// Grid step that positions are welded to, as a fraction of the model's largest extent.
const WELD_FRACTION: f32 = 1e-5;
/// How far below the opening's lowest point the cap lies, as a fraction of the model's
/// largest extent (12 mm on a 6 m boat).
const BELOW_RIM_FRACTION: f32 = 2e-3;
/// Loops enclosing less than this fraction of the model's largest extent squared are
/// dropped as degenerate.
const MIN_AREA_FRACTION: f32 = 1e-6;
/// Most openings sliced: each slice reads every triangle, so a model made of many open
/// details is not sliced without end (openings inside a cap already made are not sliced).
const MAX_SLICES: usize = 16;
/// Most insides of a closed hull searched for their rim (the largest first).
const MAX_CAVITIES: usize = 2;
/// Bisection steps for the rim of a closed hull's inside: to the model's height / 2^16
/// (0.02 mm on a 1.5 m tall boat), each step one slice of the whole mesh.
const RIM_SEARCH_STEPS: usize = 16;

/// Which water clip a model gets.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub enum ClipOption {
    /// Derived from the model: the cap of its open hull, none for a closed model.
    #[default]
    Auto,
    /// No clip: water is drawn wherever it is seen, inside an open hull too.
    None,
    /// This mesh file (glTF or OBJ), in the model's own units and axes: it is placed with
    /// the model's own scale, up axis and offset.
    File(PathBuf),
}

impl std::str::FromStr for ClipOption {
    type Err = String;
    /// `auto`, `none` or the path of a `.gltf`, `.glb` or `.obj` file (`./auto` for a file
    /// named `auto`).
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "auto" => Ok(Self::Auto),
            "none" => Ok(Self::None),
            _ if crate::ModelFormat::from_path(s.as_ref()).is_some() => Ok(Self::File(s.into())),
            _ => Err(format!("`{s}` is not a water clip: use auto, none or the path of a .gltf, .glb or .obj mesh file")),
        }
    }
}

/// What water clip a loaded model got, for printing (`water clip: ...`).
#[derive(Debug, Clone, PartialEq)]
pub enum ClipReport {
    /// An automatic cap: its height (lowest and highest, metres above the waterline, equal
    /// for one opening), its loops and triangles.
    Automatic {
        /// Lowest cap height, metres.
        low: f32,
        /// Highest cap height, metres.
        high: f32,
        /// Loops capped.
        loops: usize,
        /// Triangles in the cap.
        triangles: usize,
    },
    /// Automatic, and the model has no opening above the water.
    Closed,
    /// Automatic, and the model's openings above the water are not a hull's: no closed
    /// cross-section surrounds them (a sail, a flag, an awning of one sheet).
    NoHullOpening(usize),
    /// Automatic, and the model has openings but none could be capped; the reason.
    NotCapped(String),
    /// `none` was asked for.
    Off,
    /// Read from a mesh file.
    File {
        /// The file.
        path: PathBuf,
        /// Its triangles.
        triangles: usize,
    },
}

impl ClipReport {
    /// Whether the report is a warning: openings were found and left without a cap.
    pub fn is_warning(&self) -> bool {
        matches!(self, Self::NotCapped(_))
    }
}

impl fmt::Display for ClipReport {
    fn fmt(&self, f: &mut fmt::Formatter) -> fmt::Result {
        match self {
            Self::Automatic { low, high, loops, triangles } => {
                let at = if high - low < 0.005 { format!("y = {low:.2} m") } else { format!("y = {low:.2} to {high:.2} m") };
                let s = if *loops == 1 { "" } else { "s" };
                write!(f, "automatic cap at {at}, {loops} loop{s}, {triangles} triangles")
            }
            Self::Closed => f.write_str("none (the model is closed above the water)"),
            Self::NoHullOpening(n) => {
                write!(
                    f,
                    "none (the model's {n} opening(s) above the water are not a hull's: sheets such as sails, with no hull around them)"
                )
            }
            Self::NotCapped(why) => {
                write!(f, "none: {why}; water may show inside the hull (name a cap mesh: --clip FILE, or clip in the scene's [model])")
            }
            Self::Off => f.write_str("none (asked for)"),
            Self::File { path, triangles } => write!(f, "{} ({triangles} triangles)", path.display()),
        }
    }
}

/// The automatic cap of `mesh` (placed: metres, waterline y = 0), what was found, and the
/// openings left uncapped beside a cap that was made (one sentence each, for warnings).
pub fn auto_cap(mesh: &Mesh) -> (Mesh, ClipReport, Vec<String>) {
    let none = |why: &str| (Mesh::default(), ClipReport::NotCapped(why.to_owned()), Vec::new());
    let Some((lo, hi)) = mesh.bounds() else { return none("the model is empty") };
    let extent = (hi - lo).max_element();
    let step = WELD_FRACTION * extent;
    if !(step.is_normal() && extent.is_finite()) {
        return none("the model is too small to slice");
    }
    let welded = Welded::new(mesh, step);
    let (openings, holes) = welded.openings();
    let min_area = MIN_AREA_FRACTION * extent * extent;
    let below = BELOW_RIM_FRACTION * extent;
    let mut problems: Vec<String> = holes.iter().map(|&c| format!("the opening around {} reaches down to the water", place(c))).collect();
    let mut caps: Vec<(f32, Vec<Vec2>)> = Vec::new();
    let (mut slices, mut sheets) = (0, 0);
    for opening in &openings {
        if caps.iter().any(|(_, ring)| inside(opening.centre, ring)) {
            continue;
        }
        let height = opening.lowest - below;
        if height <= 0.0 {
            problems.push(format!("the opening around {} comes within {below:.3} m of the water", place(opening.centre)));
            continue;
        }
        if slices == MAX_SLICES {
            problems.push(format!("only the lowest {MAX_SLICES} openings were sliced"));
            break;
        }
        slices += 1;
        let section = welded.slice(height, step);
        let loops: Vec<Vec<Vec2>> = section.loops.into_iter().filter(|l| area(l).abs() > min_area).collect();
        let kept: Vec<Vec<Vec2>> = outermost(loops).into_iter().filter(|ring| opening.surrounded_by(ring)).collect();
        if kept.is_empty() && section.open > 0 {
            problems.push(format!(
                "the hull's cross-section at y = {height:.2} m is not closed ({} open piece(s): a gap in its wall)",
                section.open
            ));
        } else if kept.is_empty() {
            // Nothing at all around it below its edge: no water can be inside it.
            sheets += 1;
        }
        caps.extend(kept.into_iter().map(|ring| (height, ring)));
    }
    if caps.is_empty() && problems.is_empty() {
        // No open edge of a hull, but the hull may be a closed solid whose inside is open to
        // the sky.
        caps = cavity_caps(&welded, step, min_area, below, hi.y);
        if caps.is_empty() && openings.is_empty() {
            return (Mesh::default(), ClipReport::Closed, Vec::new());
        }
    }
    let (cap, filled) = triangulate(&caps);
    if cap.indices.is_empty() {
        let report = match (problems.is_empty(), caps.is_empty()) {
            (true, true) => ClipReport::NoHullOpening(sheets),
            (true, false) => ClipReport::NotCapped("the cross-section below the opening has no area".to_owned()),
            (false, _) => ClipReport::NotCapped(problems.join("; ")),
        };
        return (Mesh::default(), report, Vec::new());
    }
    let (low, high) = caps.iter().fold((f32::MAX, f32::MIN), |(l, h), (y, _)| (l.min(*y), h.max(*y)));
    let report = ClipReport::Automatic { low, high, loops: filled, triangles: cap.triangle_count() };
    (cap, report, problems)
}

/// Caps for a closed model whose inside is open to the sky: a hull modelled as a solid, its
/// walls' thickness joined at the gunwale, has no open edge, but its cross-section just above
/// the water has an inner loop (the inside of the walls) within the outer one. Each such
/// inside is capped just below the highest height at which an outermost loop still surrounds
/// it, that is the lowest point of the walls' top around it (found by bisection). An inside
/// that is closed above (a room under a deck) gets a cap too, inside the solid, where no line
/// of sight from outside reaches it: harmless.
fn cavity_caps(welded: &Welded, step: f32, min_area: f32, below: f32, top: f32) -> Vec<(f32, Vec<Vec2>)> {
    let low = below.min(0.5 * top);
    if top <= low {
        return Vec::new();
    }
    let sections = |h: f32| -> Vec<Vec<Vec2>> { welded.slice(h, step).loops.into_iter().filter(|l| area(l).abs() > min_area).collect() };
    let at_water = sections(low);
    let outer = outermost_indices(&at_water);
    let mut insides: Vec<&Vec<Vec2>> = (0..at_water.len()).filter(|i| !outer.contains(i)).map(|i| &at_water[i]).collect();
    insides.sort_by(|a, b| area(b).abs().total_cmp(&area(a).abs()));
    let mut caps: Vec<(f32, Vec<Vec2>)> = Vec::new();
    for inside_loop in insides.into_iter().take(MAX_CAVITIES) {
        let Some(p) = point_inside(inside_loop) else { continue };
        if caps.iter().any(|(_, ring)| inside(p, ring)) {
            continue;
        }
        let surrounds = |h: f32| outermost(sections(h)).into_iter().find(|ring| inside(p, ring));
        // Bisect between `low` (surrounded) and `top` for the highest height still surrounded.
        let (mut a, mut b) = (low, top);
        for _ in 0..RIM_SEARCH_STEPS {
            let mid = 0.5 * (a + b);
            if surrounds(mid).is_some() {
                a = mid;
            } else {
                b = mid;
            }
        }
        let height = (a - below).max(low);
        if let Some(ring) = surrounds(height) {
            caps.push((height, ring));
        }
    }
    caps
}

/// A point strictly inside the polygon `ring`: the centre of one of its ear-clipped triangles.
fn point_inside(ring: &[Vec2]) -> Option<Vec2> {
    let mut triangles: Vec<u32> = Vec::new();
    earcut::Earcut::new().earcut(ring.iter().map(|p| [p.x, p.y]), &[] as &[u32], &mut triangles);
    triangles.get(..3).map(|t| t.iter().map(|&i| ring[i as usize]).sum::<Vec2>() / 3.0)
}

/// A point seen from above, for messages: `(x, z) = (1.00, 0.00) m` (never `-0.00`).
fn place(p: Vec2) -> String {
    // Rounded first, then +0 added, which turns -0 into +0.
    let r = |v: f32| (v * 100.0).round() / 100.0 + 0.0;
    format!("(x, z) = ({:.2}, {:.2}) m", r(p.x), r(p.y))
}

/// An opening: a connected set of boundary edges wholly above the water.
#[derive(Debug)]
struct Opening {
    /// Its lowest point, metres.
    lowest: f32,
    /// The mean of its vertices, seen from above (x, z).
    centre: Vec2,
    /// Its vertices seen from above.
    points: Vec<Vec2>,
}

impl Opening {
    /// Whether `ring` goes round this opening: it holds the opening's centre or most of its
    /// points (a crescent-shaped opening's centre can lie outside it).
    fn surrounded_by(&self, ring: &[Vec2]) -> bool {
        inside(self.centre, ring) || 2 * self.points.iter().filter(|p| inside(**p, ring)).count() > self.points.len()
    }
}

/// The mesh on welded positions: triangles as welded vertex ids, degenerate ones dropped.
struct Welded {
    positions: Vec<Vec3>,
    triangles: Vec<[u32; 3]>,
}

type Edge = (u32, u32);

fn edge(a: u32, b: u32) -> Edge {
    (a.min(b), a.max(b))
}

impl Welded {
    fn new(mesh: &Mesh, step: f32) -> Self {
        let mut ids: HashMap<[i64; 3], u32> = HashMap::new();
        let mut positions = Vec::new();
        let welded: Vec<u32> = mesh
            .vertices
            .iter()
            .map(|v| {
                let key = v.position.map(|c| (c / step).round() as i64);
                *ids.entry(key).or_insert_with(|| {
                    positions.push(Vec3::from(v.position));
                    positions.len() as u32 - 1
                })
            })
            .collect();
        let triangles = mesh
            .indices
            .chunks_exact(3)
            .filter_map(|t| {
                let [a, b, c] = [t[0], t[1], t[2]].map(|i| welded.get(i as usize).copied());
                let (a, b, c) = (a?, b?, c?);
                (a != b && b != c && a != c).then_some([a, b, c])
            })
            .collect();
        Self { positions, triangles }
    }

    /// The runs of boundary edges (connected through their vertices), as openings, lowest
    /// first, and the centres of those that reach down to the water from above it: a hole at
    /// the waterline, which no cap above the water can close. A run wholly below the water
    /// cannot be seen into past the water and is left out.
    fn openings(&self) -> (Vec<Opening>, Vec<Vec2>) {
        let mut uses: HashMap<Edge, u32> = HashMap::new();
        for t in &self.triangles {
            for (a, b) in [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])] {
                *uses.entry(edge(a, b)).or_default() += 1;
            }
        }
        let mut sets = DisjointSets::new(self.positions.len());
        let boundary: Vec<Edge> = uses.into_iter().filter(|(_, n)| *n == 1).map(|(e, _)| e).collect();
        for &(a, b) in &boundary {
            sets.union(a, b);
        }
        let mut groups: HashMap<u32, Vec<u32>> = HashMap::new();
        let mut seen = vec![false; self.positions.len()];
        for v in boundary.iter().flat_map(|&(a, b)| [a, b]) {
            if !std::mem::replace(&mut seen[v as usize], true) {
                groups.entry(sets.find(v)).or_default().push(v);
            }
        }
        let (mut openings, mut holes) = (Vec::new(), Vec::new());
        for vertices in groups.into_values() {
            let ps: Vec<Vec3> = vertices.iter().map(|&v| self.positions[v as usize]).collect();
            let (lowest, highest) = ps.iter().fold((f32::MAX, f32::MIN), |(l, h), p| (l.min(p.y), h.max(p.y)));
            let points: Vec<Vec2> = ps.iter().map(|p| Vec2::new(p.x, p.z)).collect();
            let centre = points.iter().sum::<Vec2>() / points.len() as f32;
            if lowest > 0.0 {
                openings.push(Opening { lowest, centre, points });
            } else if highest > 0.0 {
                holes.push(centre);
            }
        }
        openings.sort_by(|a, b| a.lowest.total_cmp(&b.lowest));
        (openings, holes)
    }

    /// The cross-section at `height`: the closed loops (x, z) and how many open pieces.
    fn slice(&self, height: f32, step: f32) -> Section {
        let above = |v: u32| self.positions[v as usize].y > height;
        let mut segments: Vec<[Edge; 2]> = Vec::new();
        for t in &self.triangles {
            let [a, b, c] = t.map(above);
            // A triangle with a vertex on each side crosses the plane on two of its edges: the
            // two leaving the vertex alone on its side.
            let alone = match (a == b, b == c) {
                (true, true) => continue,
                (true, false) => 2,
                (false, true) => 0,
                (false, false) => 1,
            };
            let (v, o1, o2) = (t[alone], t[(alone + 1) % 3], t[(alone + 2) % 3]);
            segments.push([edge(v, o1), edge(v, o2)]);
        }
        let point = |(a, b): Edge| {
            let (pa, pb) = (self.positions[a as usize], self.positions[b as usize]);
            let p = pa.lerp(pb, (height - pa.y) / (pb.y - pa.y));
            Vec2::new(p.x, p.z)
        };
        let chains = chain(&segments);
        let mut section = Section::default();
        for (keys, closed) in chains {
            if !closed {
                section.open += 1;
                continue;
            }
            let mut ring: Vec<Vec2> = Vec::with_capacity(keys.len());
            for p in keys.into_iter().map(point) {
                if ring.last().is_none_or(|q: &Vec2| q.distance(p) > step) {
                    ring.push(p);
                }
            }
            while ring.len() > 1 && ring[0].distance(ring[ring.len() - 1]) <= step {
                ring.pop();
            }
            if ring.len() >= 3 {
                section.loops.push(ring);
            }
        }
        section
    }
}

#[derive(Debug, Default)]
struct Section {
    loops: Vec<Vec<Vec2>>,
    open: usize,
}

/// Chains segments (each joining two crossed edges) into runs of crossed edges: closed
/// loops, and open pieces where the surface ends at a boundary edge. An edge crossed by
/// more than two segments (a non-manifold mesh) joins whichever come first.
fn chain(segments: &[[Edge; 2]]) -> Vec<(Vec<Edge>, bool)> {
    let mut at: HashMap<Edge, Vec<usize>> = HashMap::new();
    for (i, s) in segments.iter().enumerate() {
        for e in s {
            at.entry(*e).or_default().push(i);
        }
    }
    let mut used = vec![false; segments.len()];
    let mut out = Vec::new();
    let next = |from: Edge, used: &mut Vec<bool>| -> Option<Edge> {
        let &s = at.get(&from)?.iter().find(|&&s| !used[s])?;
        used[s] = true;
        let [a, b] = segments[s];
        Some(if a == from { b } else { a })
    };
    for start in 0..segments.len() {
        if used[start] {
            continue;
        }
        used[start] = true;
        let [first, second] = segments[start];
        let mut run = vec![first, second];
        while let Some(e) = next(run[run.len() - 1], &mut used) {
            run.push(e);
            if e == first {
                break;
            }
        }
        if run.len() > 3 && run[run.len() - 1] == first {
            run.pop();
            out.push((run, true));
            continue;
        }
        // Open: extend backwards from the first edge too, so the piece is counted once.
        let mut back = vec![first];
        while let Some(e) = next(back[back.len() - 1], &mut used) {
            back.push(e);
        }
        back.reverse();
        back.extend(run.into_iter().skip(1));
        out.push((back, false));
    }
    out
}

/// The signed area of a closed polygon (x, z).
fn area(ring: &[Vec2]) -> f32 {
    let n = ring.len();
    0.5 * (0..n).map(|i| ring[i].perp_dot(ring[(i + 1) % n])).sum::<f32>()
}

/// Whether `p` is inside the closed polygon `ring` (even-odd rule).
fn inside(p: Vec2, ring: &[Vec2]) -> bool {
    let mut odd = false;
    let n = ring.len();
    for i in 0..n {
        let (a, b) = (ring[i], ring[(i + n - 1) % n]);
        if (a.y > p.y) != (b.y > p.y) && p.x < a.x + (p.y - a.y) * (b.x - a.x) / (b.y - a.y) {
            odd = !odd;
        }
    }
    odd
}

/// The loops that no larger loop contains (by their first point; loops of one slice do not
/// cross).
fn outermost(mut loops: Vec<Vec<Vec2>>) -> Vec<Vec<Vec2>> {
    outermost_indices(&loops).into_iter().map(|i| std::mem::take(&mut loops[i])).collect()
}

/// Indices of [`outermost`]'s loops in `loops`.
fn outermost_indices(loops: &[Vec<Vec2>]) -> Vec<usize> {
    let mut order: Vec<usize> = (0..loops.len()).collect();
    order.sort_by(|&a, &b| area(&loops[b]).abs().total_cmp(&area(&loops[a]).abs()));
    let bounds: Vec<(Vec2, Vec2)> =
        loops.iter().map(|l| l.iter().fold((Vec2::MAX, Vec2::MIN), |(lo, hi), p| (lo.min(*p), hi.max(*p)))).collect();
    let mut kept: Vec<usize> = Vec::new();
    for i in order {
        let p = loops[i][0];
        let contained = kept.iter().any(|&k| {
            let (lo, hi) = bounds[k];
            p.cmpge(lo).all() && p.cmple(hi).all() && inside(p, &loops[k])
        });
        if !contained {
            kept.push(i);
        }
    }
    kept
}

/// The cap mesh: each loop filled at its height, facing up; and how many loops gave
/// triangles (earcut gives none for a loop that folds onto itself).
fn triangulate(caps: &[(f32, Vec<Vec2>)]) -> (Mesh, usize) {
    let mut mesh = Mesh::default();
    let mut filled = 0;
    let mut earcut = earcut::Earcut::new();
    let mut triangles: Vec<u32> = Vec::new();
    for (height, ring) in caps {
        earcut.earcut(ring.iter().map(|p| [p.x, p.y]), &[] as &[u32], &mut triangles);
        let base = mesh.vertices.len() as u32;
        mesh.vertices.extend(ring.iter().map(|p| Vertex {
            position: [p.x, *height, p.y],
            normal: [0.0, 1.0, 0.0],
            color: [1.0; 3],
            uv: [0.0; 2],
        }));
        mesh.indices.extend(triangles.iter().map(|i| base + i));
        filled += usize::from(!triangles.is_empty());
    }
    (mesh, filled)
}

/// Union-find over welded vertex ids.
struct DisjointSets {
    parent: Vec<u32>,
}

impl DisjointSets {
    fn new(n: usize) -> Self {
        Self { parent: (0..n as u32).collect() }
    }

    fn find(&mut self, mut v: u32) -> u32 {
        while self.parent[v as usize] != v {
            let grand = self.parent[self.parent[v as usize] as usize];
            self.parent[v as usize] = grand;
            v = grand;
        }
        v
    }

    fn union(&mut self, a: u32, b: u32) {
        let (ra, rb) = (self.find(a), self.find(b));
        self.parent[ra as usize] = rb;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const GREY: [f32; 3] = [0.5; 3];

    /// A box's bottom and four walls, without a top: an open hull of flat quads, each with
    /// vertices of its own (as a glTF without normals is loaded).
    fn open_box(m: &mut Mesh, lo: Vec3, hi: Vec3) {
        let first = m.indices.len();
        m.cuboid(lo, hi, GREY);
        // The cuboid's fifth quad is its top (+y).
        m.indices.drain(first + 24..first + 30);
    }

    /// The open box of the tests with a hole in its +x wall (x = 3) from y = -0.2 up to
    /// `top`, z in [-0.3, 0.3]: the walls are bands of quads split at the hole's bottom and
    /// top, so that every edge is shared (no T-junction).
    fn holed_hull(top: f32) -> Mesh {
        mesh(|m| {
            let (x0, x1, z0, z1) = (-3.0, 3.0, -1.0, 1.0);
            m.quad(Vec3::new(x0, -0.5, z0), Vec3::new(x1, -0.5, z0), Vec3::new(x1, -0.5, z1), Vec3::new(x0, -0.5, z1), GREY);
            for (band, (y0, y1)) in [(-0.5, -0.2), (-0.2, top), (top, 0.8)].into_iter().enumerate() {
                let wall = |m: &mut Mesh, a: Vec2, b: Vec2| {
                    m.quad(Vec3::new(a.x, y0, a.y), Vec3::new(b.x, y0, b.y), Vec3::new(b.x, y1, b.y), Vec3::new(a.x, y1, a.y), GREY)
                };
                let corners = [Vec2::new(x0, z0), Vec2::new(x1, z0), Vec2::new(x1, z1), Vec2::new(x0, z1)];
                for i in 0..4 {
                    let (a, b) = (corners[i], corners[(i + 1) % 4]);
                    if band == 1 && i == 1 {
                        // The +x wall around the hole: z from -1 to -0.3 and from 0.3 to 1.
                        wall(m, a, Vec2::new(x1, -0.3));
                        wall(m, Vec2::new(x1, 0.3), b);
                    } else if i == 1 {
                        wall(m, a, Vec2::new(x1, -0.3));
                        wall(m, Vec2::new(x1, -0.3), Vec2::new(x1, 0.3));
                        wall(m, Vec2::new(x1, 0.3), b);
                    } else {
                        wall(m, a, b);
                    }
                }
            }
        })
    }

    #[test]
    fn a_hole_below_the_cap_is_reported_beside_the_cap() {
        let (cap, report, uncapped) = auto_cap(&holed_hull(0.7));
        assert_eq!(automatic(&report).2, 1, "{report}");
        assert!((cap_area(&cap) - 12.0).abs() < 1e-3, "{}", cap_area(&cap));
        assert_eq!(uncapped.len(), 1, "{uncapped:?}");
        assert!(uncapped[0].contains("(3.00, 0.00) m reaches down to the water"), "{}", uncapped[0]);
    }

    fn mesh(f: impl FnOnce(&mut Mesh)) -> Mesh {
        let mut m = Mesh::default();
        f(&mut m);
        m
    }

    /// The cap's area seen from above and its heights.
    fn cap_area(cap: &Mesh) -> f32 {
        cap.indices
            .chunks_exact(3)
            .map(|t| {
                let [a, b, c] = [t[0], t[1], t[2]].map(|i| Vec3::from(cap.vertices[i as usize].position));
                0.5 * (b - a).cross(c - a).y.abs()
            })
            .sum()
    }

    fn automatic(report: &ClipReport) -> (f32, f32, usize) {
        match report {
            ClipReport::Automatic { low, high, loops, .. } => (*low, *high, *loops),
            other => panic!("expected a cap, got {other:?} ({other})"),
        }
    }

    #[test]
    fn an_open_hull_is_capped_just_below_its_rim() {
        let m = mesh(|m| open_box(m, Vec3::new(-3.0, -0.5, -1.0), Vec3::new(3.0, 0.8, 1.0)));
        let (cap, report, uncapped) = auto_cap(&m);
        let (low, high, loops) = automatic(&report);
        let below = BELOW_RIM_FRACTION * 6.0;
        assert_eq!(loops, 1);
        assert!((low - (0.8 - below)).abs() < 1e-5 && low == high, "{low} {high}");
        assert!((cap_area(&cap) - 12.0).abs() < 1e-3, "the whole 6 x 2 m opening: {}", cap_area(&cap));
        assert!(cap.vertices.iter().all(|v| v.position[1] == low));
        assert!(uncapped.is_empty(), "{uncapped:?}");
        assert!(report.to_string().starts_with("automatic cap at y = 0.79 m, 1 loop, "), "{report}");
    }

    #[test]
    fn a_double_wall_a_mast_and_a_seat_leave_one_outer_loop() {
        let m = mesh(|m| {
            open_box(m, Vec3::new(-3.0, -0.5, -1.0), Vec3::new(3.0, 0.8, 1.0));
            // The inner wall, not joined to the outer: its rim is a second opening.
            open_box(m, Vec3::new(-2.9, -0.4, -0.9), Vec3::new(2.9, 0.75, 0.9));
            m.cuboid(Vec3::new(-0.05, -0.4, -0.05), Vec3::new(0.05, 3.0, 0.05), GREY);
            m.cuboid(Vec3::new(-0.5, 0.2, -0.8), Vec3::new(0.5, 0.3, 0.8), GREY);
        });
        let (cap, report, uncapped) = auto_cap(&m);
        let (low, _, loops) = automatic(&report);
        assert_eq!(loops, 1, "{report}");
        assert!(low < 0.75, "below the lower (inner) rim: {low}");
        assert!((cap_area(&cap) - 12.0).abs() < 1e-3, "the outer wall's section: {}", cap_area(&cap));
        assert!(uncapped.is_empty(), "{uncapped:?}");
    }

    #[test]
    fn disjoint_hulls_each_get_a_cap() {
        let m = mesh(|m| {
            open_box(m, Vec3::new(-3.0, -0.5, 0.5), Vec3::new(3.0, 0.8, 1.5));
            open_box(m, Vec3::new(-3.0, -0.5, -1.5), Vec3::new(3.0, 0.6, -0.5));
        });
        let (cap, report, _) = auto_cap(&m);
        let (low, high, loops) = automatic(&report);
        assert_eq!(loops, 2);
        assert!(low < 0.6 && (0.6..0.8).contains(&high), "each below its own rim: {low} {high}");
        assert!((cap_area(&cap) - 12.0).abs() < 1e-3, "{}", cap_area(&cap));
        assert!(report.to_string().contains(" to "), "two heights: {report}");
    }

    #[test]
    fn a_closed_hull_with_a_sail_of_one_sheet_needs_no_cap() {
        let rig = |m: &mut Mesh| {
            m.cuboid(Vec3::new(-0.05, 0.8, -0.05), Vec3::new(0.05, 5.0, 0.05), GREY);
            m.triangle(Vec3::new(0.1, 1.0, 0.0), Vec3::new(0.1, 4.5, 0.0), Vec3::new(2.5, 1.0, 0.0), GREY);
        };
        let closed = mesh(|m| {
            m.cuboid(Vec3::new(-3.0, -0.5, -1.0), Vec3::new(3.0, 0.8, 1.0), GREY);
            rig(m);
        });
        let (cap, report, uncapped) = auto_cap(&closed);
        assert_eq!(report, ClipReport::NoHullOpening(1));
        assert!(cap.indices.is_empty() && uncapped.is_empty() && !report.is_warning());
        // Over an open hull, the sail is inside the hull's cap and not sliced on its own.
        let open = mesh(|m| {
            open_box(m, Vec3::new(-3.0, -0.5, -1.0), Vec3::new(3.0, 0.8, 1.0));
            rig(m);
        });
        let (_, report, uncapped) = auto_cap(&open);
        assert_eq!(automatic(&report).2, 1, "{report}");
        assert!(uncapped.is_empty(), "{uncapped:?}");
    }

    /// A hull as a closed solid: outer and inner walls (each an open box) joined by a flat
    /// gunwale at y = 0.8, so that no edge is open; its inside reaches down to y = -0.4.
    fn solid_bowl(m: &mut Mesh) {
        let (o0, o1) = (Vec3::new(-3.0, -0.5, -1.0), Vec3::new(3.0, 0.8, 1.0));
        let (i0, i1) = (Vec3::new(-2.9, -0.4, -0.9), Vec3::new(2.9, 0.8, 0.9));
        open_box(m, o0, o1);
        open_box(m, i0, i1);
        let outer = [Vec2::new(o0.x, o0.z), Vec2::new(o1.x, o0.z), Vec2::new(o1.x, o1.z), Vec2::new(o0.x, o1.z)];
        let inner = [Vec2::new(i0.x, i0.z), Vec2::new(i1.x, i0.z), Vec2::new(i1.x, i1.z), Vec2::new(i0.x, i1.z)];
        let at = |p: Vec2| Vec3::new(p.x, 0.8, p.y);
        for k in 0..4 {
            let n = (k + 1) % 4;
            m.quad(at(outer[k]), at(outer[n]), at(inner[n]), at(inner[k]), GREY);
        }
    }

    #[test]
    fn a_closed_solid_hull_open_to_the_sky_is_capped_below_its_gunwale() {
        for sail in [false, true] {
            let m = mesh(|m| {
                solid_bowl(m);
                if sail {
                    m.triangle(Vec3::new(0.1, 1.0, 0.0), Vec3::new(0.1, 4.5, 0.0), Vec3::new(2.5, 1.0, 0.0), GREY);
                }
            });
            let (cap, report, uncapped) = auto_cap(&m);
            let (low, high, loops) = automatic(&report);
            let height = if sail { 4.5 + 0.5 } else { 1.3 };
            let below = BELOW_RIM_FRACTION * 6.0f32.max(height);
            assert_eq!(loops, 1, "sail={sail}: {report}");
            assert!((low - (0.8 - below)).abs() < 1e-3 && low == high, "sail={sail}: {low}, expected {}", 0.8 - below);
            assert!((cap_area(&cap) - 12.0).abs() < 1e-3, "sail={sail}: the outer wall's section: {}", cap_area(&cap));
            assert!(uncapped.is_empty(), "{uncapped:?}");
        }
    }

    /// The built-in boat's own mesh, whose hand-made cap is its opening at gunwale height:
    /// the automatic cap (from its foredeck's open edge, just below it) covers the same area
    /// within 1%. Its transom meets the hull with T-junctions, whose open edges run down to the
    /// keel: reported, not capped.
    #[test]
    fn the_built_in_boat_gets_an_automatic_cap_like_its_hand_made_one() {
        let (boat, hand_made) = water_ssr::scene::boat::default_boat();
        let (cap, report, uncapped) = auto_cap(&boat);
        let (low, _, loops) = automatic(&report);
        let (area, hand_area) = (cap_area(&cap), cap_area(&hand_made));
        assert_eq!(loops, 1, "{report}");
        assert!((area - hand_area).abs() < 0.01 * hand_area, "{area} vs the hand-made {hand_area}");
        let hand_low = hand_made.bounds().unwrap().0.y;
        assert!(low < hand_low && low > hand_low - 0.05, "{low} vs the gunwale's lowest {hand_low}");
        assert_eq!(uncapped.len(), 1, "{uncapped:?}");
        assert!(uncapped[0].contains("(x, z) = (-3.00, 0.00) m reaches down to the water"), "{}", uncapped[0]);
    }

    #[test]
    fn a_closed_model_needs_no_cap() {
        let m = mesh(|m| {
            m.cuboid(Vec3::new(-3.0, -0.5, -1.0), Vec3::new(3.0, 0.8, 1.0), GREY);
            // Open only below the water (a fin's open top inside the hull, unseen).
            open_box(m, Vec3::new(-0.2, -1.5, -0.02), Vec3::new(0.2, -0.6, 0.02));
        });
        let (cap, report, _) = auto_cap(&m);
        assert_eq!(report, ClipReport::Closed);
        assert!(cap.indices.is_empty());
        assert_eq!(report.to_string(), "none (the model is closed above the water)");
    }

    #[test]
    fn openings_that_cannot_be_capped_are_reported_without_a_panic() {
        let cases: Vec<(&str, Mesh, &str)> = vec![
            ("empty", Mesh::default(), "empty"),
            (
                "a wall with a gap",
                mesh(|m| {
                    open_box(m, Vec3::new(-3.0, -0.5, -1.0), Vec3::new(3.0, 0.8, 1.0));
                    // Drop the +x wall's two triangles (the third quad): the section is a U.
                    m.indices.drain(12..18);
                }),
                "reaches down to the water",
            ),
            ("a hole in the wall up past the cap's height", holed_hull(0.795), "is not closed"),
            (
                "a vertical sheet (a zero-area loop)",
                mesh(|m| {
                    m.quad(
                        Vec3::new(-1.0, -0.5, 0.0),
                        Vec3::new(1.0, -0.5, 0.0),
                        Vec3::new(1.0, 1.0, 0.0),
                        Vec3::new(-1.0, 1.0, 0.0),
                        GREY,
                    );
                }),
                "reaches down to the water",
            ),
            ("a rim at the waterline", mesh(|m| open_box(m, Vec3::new(-3.0, -0.5, -1.0), Vec3::new(3.0, 0.005, 1.0))), "comes within"),
            (
                "degenerate triangles and bad indices",
                {
                    let mut m = mesh(|m| m.triangle(Vec3::ZERO, Vec3::X, Vec3::Y, GREY));
                    m.indices = vec![0, 0, 1, 1, 2, 9];
                    m
                },
                "",
            ),
        ];
        for (name, m, says) in cases {
            let (cap, report, _) = std::panic::catch_unwind(|| auto_cap(&m)).unwrap_or_else(|_| panic!("{name}: panicked"));
            assert!(cap.indices.is_empty(), "{name}: {report}");
            assert!(!matches!(report, ClipReport::Automatic { .. }), "{name}: {report}");
            assert!(report.to_string().contains(says), "{name}: `{report}` does not say `{says}`");
        }
    }

    #[test]
    fn slices_chain_into_loops_and_open_pieces() {
        // A square tube with one wall missing, sliced half way up: one open piece of three
        // segments; the whole tube: one closed loop of four points.
        let tube = |walls: usize| {
            mesh(|m| {
                open_box(m, Vec3::splat(-1.0), Vec3::splat(1.0));
                m.indices.truncate(6 * walls);
            })
        };
        let w = Welded::new(&tube(4), 1e-5);
        let s = w.slice(0.0, 1e-5);
        assert_eq!((s.loops.len(), s.open), (1, 0));
        assert!((area(&s.loops[0]).abs() - 4.0).abs() < 1e-5);
        let s = Welded::new(&tube(3), 1e-5).slice(0.0, 1e-5);
        assert_eq!((s.loops.len(), s.open), (0, 1));
    }

    #[test]
    fn clip_options_parse() {
        assert_eq!("auto".parse::<ClipOption>(), Ok(ClipOption::Auto));
        assert_eq!("none".parse::<ClipOption>(), Ok(ClipOption::None));
        assert_eq!("caps/hull.OBJ".parse::<ClipOption>(), Ok(ClipOption::File("caps/hull.OBJ".into())));
        for bad in ["", "Auto", "cap.fbx", "cap"] {
            let e = bad.parse::<ClipOption>().unwrap_err();
            assert!(e.contains("use auto, none or the path of a .gltf, .glb or .obj mesh file"), "{bad}: {e}");
        }
    }
}
