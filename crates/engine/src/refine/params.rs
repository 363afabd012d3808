//! The parameters of a run ([`Params`]) and their one text form, shared by the CLI, the
//! embed attributes, the link fragment and the JavaScript API.

use super::*;

/// Parameters of one refinement run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct Params {
    /// Minimum angle θ in degrees; triangles with a smaller angle are split. 0 disables the
    /// quality bound (only the area bound and encroachment act).
    pub min_angle: f64,
    /// Global maximum triangle area (Triangle's `-a`).
    pub max_area: Option<f64>,
    /// Diametral circles (Ruppert) or lenses (§6.4).
    pub encroachment: Encroachment,
    /// The order of the bad-triangle queue.
    pub queue: QueueOrder,
    /// Largest number of Steiner vertices to insert (Triangle's `-S`). Deleted vertices
    /// count: the budget bounds the work, so every run ends.
    pub max_steiner: Option<usize>,
    /// Mesh the convex hull (`-c`).
    pub convex_hull: bool,
    /// Keep triangles outside the segments (the hull becomes a segment boundary).
    pub keep_exterior: bool,
    /// §6.2: split a subsegment that ends at an input vertex shared with another segment on
    /// a concentric circular shell (a power-of-two distance from that vertex, Fig. 25), and
    /// leave alone skinny triangles whose small angle is an input angle between two segments.
    /// Off: Ruppert's algorithm as §3 states it (midpoints, every skinny triangle split).
    pub shells: bool,
    /// The Terminator (§6.3, Figs. A.1–A.2): concentric shells plus SPLITPERMITTED, which
    /// declines subsegment splits that would create an edge shorter than an existing one at a
    /// small input angle. Implies [`Params::shells`]; triangles are judged by their
    /// non-input angles only (Fig. A.1, Line 8).
    pub terminator: Option<TerminatorOptions>,
    /// Range-restricted segment splitting (§7.3, Fig. 36): subsegment lengths kept of the
    /// form `c·2^x`, `c` in `[1, √2)` for circles or `[1, √3)` for lenses and Chew; shells
    /// take priority at apices.
    pub range_restricted: bool,
    /// A stronger quality bound away from segments (§7.2).
    pub interior: Option<InteriorBound>,
    /// Corner-lopping (§6.1, Fig. 22) as a comparison mode: small input angles are cut off by
    /// shields of radius lfs(a)/3 before refinement and filled with fans afterwards.
    pub corner_lop: bool,
    /// Off-centers (Üngör; Triangle 1.6): insert the point on the bisector of the shortest
    /// edge that makes a triangle of exactly the angle bound with it, when that point is
    /// nearer the edge than the circumcenter. Beyond the paper.
    pub offcenter: bool,
    /// Miller, Pav and Walkington's rule, as Triangle 1.6 applies it: a skinny triangle whose
    /// shortest edge joins two segments meeting at a vertex, both ends at the same distance
    /// from it (one concentric shell), is not split. Beyond the paper.
    pub mpw: bool,
    /// Triangle 1.6's rule for where shells apply: at an apex outside any subsegment cluster
    /// (its angle is 60° or more), a subsegment is split on a shell only if one triangle
    /// spanned from it to the other segment at that apex when it reached the head of the
    /// queue, before the deletions in its diametral circle (`splitencsegs`' "acute" test,
    /// [`SegEntry::sides`]); elsewhere at its midpoint. Apices in a cluster keep §6.2's shells, which the
    /// Terminator needs. Off: shells at every apex, as §6.2 states. Beyond the paper; the
    /// mesher's default (`bench/mesher.py`: about 3% fewer triangles).
    pub local_shells: bool,
    /// Before the triangles are refined, split every subsegment longer than any edge of a
    /// triangle meeting both bounds can be (an edge of length L in a triangle with no angle
    /// below θ leaves it an area of at least L² tan θ / 4), except at the apex of a
    /// subsegment cluster (§6.3), where skinny triangles may stay. Such a subsegment would be
    /// split later in any case, after the interior beside it had been refined, and the free
    /// vertices in its diametral circle deleted with lenses. The cuts are at midpoints (or
    /// §7.3's legal lengths with range-restricted splitting), never on shells. Beyond the
    /// paper.
    pub presplit: bool,
    /// Above the angle bound Table 1 proves at 60° (20.7° with circles, 25.7° with lenses),
    /// an apex whose input angle is at least the bound is no reason to leave a triangle
    /// skinny: the Terminator declines no subsegment split there, and Miller, Pav and
    /// Walkington's rule ([`Params::mpw`]) does not spare a triangle whose shortest edge has
    /// both ends on one shell around an apex wider than 1.2 times the bound. A triangle meeting the bound fits in such a corner;
    /// the declines only left skinny triangles the Terminator cannot bound either (a 45° wedge
    /// at 33° kept two at 22.5°, and then one at 29.5° spared by the rule, where Triangle
    /// leaves none). Narrower apices are treated as Fig. A.2 says. Beyond the paper; the
    /// mesher's default (`bench/real.py` prints its effect on `../shared/real-inputs`).
    pub wide_apices: bool,
    /// Once both queues are empty, remove each free vertex whose deletion leaves only
    /// triangles within the angle bound and no subsegment encroached, and each vertex
    /// refinement put on a segment whose two subsegments can be joined the same way
    /// (`coarsen` in the text form; [`Event::Coarsen`]). Refinement
    /// keeps vertices a later insertion made unnecessary, most of all in gradings from tiny
    /// features; the mesh stays constrained Delaunay and no triangle below the bound is made.
    /// Not where an area bound or a size field bounds the triangles' size: the bound places
    /// most vertices there, and few could go. Beyond the paper; the mesher's default.
    ///
    /// [`Event::Coarsen`]: crate::trace::Event::Coarsen
    pub coarsen: bool,
    /// Where no Steiner vertex may go (Triangle's `-Y` and `-YY`): nowhere banned, not on the
    /// boundary (subsegments with the domain on one side only), or not on any segment. A
    /// subsegment that may not be split is never queued; a circumcenter that encroaches upon
    /// it is rejected and the split declined ([`DeclineWhy::NoSteiner`]), so the triangle
    /// stays as it is: the angle bound is then not guaranteed (Triangle's behaviour).
    /// Beyond the paper.
    pub no_steiner: SteinerBan,
    /// A size field (`size=` in the text form): the longest edge wanted at `(x, y)`, as an
    /// expression ([`crate::field::SizeExpr`]: `0.02 + 0.1*hypot(x-1, y)`). A triangle with an
    /// edge longer than the field at the edge's midpoint is split at its circumcenter, as
    /// Triangle's `triunsuitable` would. Beyond the paper.
    pub size: Option<String>,
    /// The floor of the size field (`size-floor=`): it is never followed below this length.
    /// `None`: a thousandth of the domain's bounding-box diagonal.
    pub size_floor: Option<f64>,
    /// Holes by nesting (`holes=auto`): hole points are found from the segments alone
    /// ([`crate::faces::holes_by_nesting`]: faces at even depth), added to those given.
    pub holes_auto: bool,
}

/// Segments on which refinement may not put vertices ([`Params::no_steiner`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
pub enum SteinerBan {
    /// Subsegments are split as the algorithm says.
    #[default]
    Off,
    /// No vertex on the boundary: subsegments with triangles on one side only (`-Y`).
    Boundary,
    /// No vertex on any segment (`-YY`).
    Segments,
}

const BANS: &[(&str, SteinerBan)] = &[
    ("off", SteinerBan::Off),
    ("boundary", SteinerBan::Boundary),
    ("segments", SteinerBan::Segments),
];

impl std::str::FromStr for SteinerBan {
    type Err = String;
    /// `off`, `boundary` or `segments`.
    fn from_str(s: &str) -> Result<Self, String> {
        choose("no-steiner", s, BANS)
    }
}

impl std::fmt::Display for SteinerBan {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(BANS.iter().find(|b| b.1 == *self).map_or("off", |b| b.0))
    }
}

/// The Terminator's options (§6.3): which of SPLITPERMITTED's conditions may permit a split,
/// and how `d` of Line 19 is measured.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(default)]
pub struct TerminatorOptions {
    /// A: `r_min ≥ d` — no new edge shorter than an existing one.
    pub a: bool,
    /// B: the triangle is too large (area bound).
    pub b: bool,
    /// C: the subsegment's length is not a power of two.
    pub c: bool,
    /// D: the subsegment has a cluster at each end.
    pub d: bool,
    /// E: the cluster has a shorter subsegment.
    pub e: bool,
    /// F: no ancestor of the new vertex lies in the relative interior of the segment.
    pub f: bool,
    /// `d` of Fig. A.1 Line 19.
    pub radius: RadiusRule,
}

impl Default for TerminatorOptions {
    fn default() -> Self {
        TerminatorOptions {
            a: true,
            b: true,
            c: true,
            d: true,
            e: true,
            f: true,
            radius: RadiusRule::Grandparent,
        }
    }
}

impl TerminatorOptions {
    /// Parses a set of condition letters, e.g. `"ABCDE"` (F off) or `"ACE"`; a `d`-rule
    /// suffix `+edge` selects the shortest-edge substitute of §6.5.
    pub fn parse(s: &str) -> Result<TerminatorOptions, String> {
        let (letters, rule) = match s.split_once('+') {
            Some((l, r)) => (l, Some(r)),
            None => (s, None),
        };
        let mut o = TerminatorOptions {
            a: false,
            b: false,
            c: false,
            d: false,
            e: false,
            f: false,
            radius: RadiusRule::Grandparent,
        };
        for ch in letters.chars() {
            match ch.to_ascii_uppercase() {
                'A' => o.a = true,
                'B' => o.b = true,
                'C' => o.c = true,
                'D' => o.d = true,
                'E' => o.e = true,
                'F' => o.f = true,
                _ => {
                    return Err(format!(
                        "unknown Terminator condition '{ch}' (the conditions are A–F)"
                    ))
                }
            }
        }
        match rule {
            None | Some("rg") | Some("grandparent") => {}
            Some("edge") | Some("shortest") => o.radius = RadiusRule::ShortestEdge,
            Some(r) => return Err(format!("unknown rule '{r}' for d (use +rg or +edge)")),
        }
        Ok(o)
    }

    /// The `terminator` parameter's value (the CLI's `--terminator=…` too): `off` for no
    /// Terminator, else as [`FromStr`](std::str::FromStr) (`on`, `none`, letters, `+edge`).
    pub fn parse_setting(v: &str) -> Result<Option<TerminatorOptions>, String> {
        match v {
            "off" | "false" | "no" | "0" => Ok(None),
            t => t.parse().map(Some),
        }
    }

    /// The enabled conditions as letters.
    pub fn letters(&self) -> String {
        [
            (self.a, 'A'),
            (self.b, 'B'),
            (self.c, 'C'),
            (self.d, 'D'),
            (self.e, 'E'),
            (self.f, 'F'),
        ]
        .iter()
        .filter(|x| x.0)
        .map(|x| x.1)
        .collect()
    }
}

/// How the Terminator measures `d` (Fig. A.1, Line 19).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
pub enum RadiusRule {
    /// `d = r_g`, the insertion radius of the youngest endpoint of the triangle's shortest
    /// edge (the rejected circumcenter's parent, the new vertex's grandparent).
    #[default]
    Grandparent,
    /// `d` = the length of the triangle's shortest edge (§6.5's substitute).
    ShortestEdge,
}

/// The two strategies of §7.2 for a better bound away from segments.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum InteriorBound {
    /// B = 1 (30°) for triangles with no vertex in a segment's interior; the chosen bound
    /// for the others.
    SegmentFree,
    /// Try every triangle with ratio above 1; when its circumcenter encroaches, split only
    /// the subsegments whose new vertex's insertion radius (the split point's distance to the
    /// nearer end; half the length for a midpoint) is at least the triangle's shortest edge.
    /// The guard applies to every such triangle, above the chosen bound too (§7.2), so near
    /// segments only the base bound of the encroachment rule is guaranteed.
    RadiusGuarded,
}

impl Default for Params {
    fn default() -> Self {
        Params {
            min_angle: 20.0,
            max_area: None,
            encroachment: Encroachment::DiametralCircle,
            queue: QueueOrder::Buckets,
            max_steiner: Some(5_000_000),
            convex_hull: false,
            keep_exterior: false,
            shells: false,
            terminator: None,
            range_restricted: false,
            interior: None,
            corner_lop: false,
            offcenter: false,
            mpw: false,
            local_shells: false,
            presplit: false,
            wide_apices: false,
            coarsen: false,
            no_steiner: SteinerBan::Off,
            size: None,
            size_floor: None,
            holes_auto: false,
        }
    }
}

impl Params {
    /// The engine's best, the default of the mesher's every surface — the CLI's `-q`, the JS API, the Python package — (chosen by `bench/mesher.py` against Triangle on
    /// inputs nobody tuned for): the Terminator (§6.3; Figs. A.1–A.2's conditions A–E) with lenses
    /// tied to the angle bound (the diametral lens of §6.4 at 30°, as Triangle 1.6 tests
    /// encroachment), Üngör's off-centers, Triangle's shortest-edge-first queue, Triangle's rule
    /// for where shells apply ([`Params::local_shells`]) and Miller, Pav and Walkington's rule as
    /// Triangle applies it ([`Params::mpw`]); with an area bound, subsegments are first split to
    /// the length both bounds need ([`Params::presplit`]). On 60 inputs (Triangle's examples, 29
    /// real outlines, generated outlines and small angles), 2026-12-18: 0.949/0.958/0.969/0.952
    /// of Triangle's triangles at 20/25/30/33° (0.985/0.986/0.999/0.988 on the 48 without the
    /// small angles), and 2 of 240 runs with more triangles below the bound than Triangle's
    /// (4 with condition F), both near generated small input angles; without MPW's rule
    /// (2026-12-16, 48 inputs) 0.989/0.990/1.002/0.992. Then Triangle's acute test taken
    /// before the deletions, the presplit at midpoints and coarsening ([`Params::coarsen`]):
    /// on `../shared/real-inputs` (`bench/real.py`, `bench/results.md` of 2026-12-25) 0.981 of
    /// Triangle's triangles at 20/25° and 0.969 at 30/33° before, 0.961 at 20–33° after (with
    /// coarsening's stars capped at 6 triangles; 0.958 without the cap), runs at 1.05× or more
    /// 5 → 4 of 252; on `bench/mesher.py`'s 60 inputs 0.940/0.940/0.953/0.950 at 20/25/30/33°
    /// (0.949/0.958/0.969/0.952 before), for about a sixth more process time there. With
    /// vertices on segments coarsened too: 0.942 on `../shared/real-inputs`, 3 runs of 252 at
    /// 1.05× or more (`bench/results.md`, 2026-12-25T10:37Z).
    pub fn best() -> Params {
        Params {
            encroachment: Encroachment::BoundLens,
            // Fig. A.2's SPLITPERMITTED (Lines 27–35: C, D, E, A) with Fig. A.1's Line 21, δ(t):
            // B. Conditions A–E.
            // Condition F (§6.3, optional) is off: it lets a trigger vertex into a cluster whose
            // rejected circumcenter has no ancestor on the subsegment's segment, and on fans of
            // spokes that split one more shell ring of skinny triangles (gen-fan-8-s8 at 20°:
            // 29 triangles below the bound with F, 20 without, Triangle 18).
            terminator: Some(TerminatorOptions {
                f: false,
                ..Default::default()
            }),
            offcenter: true,
            queue: QueueOrder::Shortest,
            local_shells: true,
            presplit: true,
            mpw: true,
            wide_apices: true,
            coarsen: true,
            ..Params::default()
        }
    }

    /// Concentric-shell splitting is on (by itself or as part of the Terminator).
    pub fn uses_shells(&self) -> bool {
        self.shells || self.terminator.is_some()
    }
}

// ----- the one text form -----

/// The parameters' names in their text form (CLI long options, embed attributes, link
/// fragments, `setParams` and `Refinery.refine`), in the order [`Params::pairs`] gives them.
pub const PARAM_NAMES: &[&str] = &[
    "angle",
    "area",
    "encroachment",
    "terminator",
    "shells",
    "range-restricted",
    "offcenter",
    "corner-lop",
    "mpw",
    "local-shells",
    "presplit",
    "wide-apices",
    "coarsen",
    "no-steiner",
    "queue",
    "interior",
    "budget",
    "convex-hull",
    "size",
    "size-floor",
    "holes",
];

/// Parses one of `choices` (`(text, value)`), or says which texts are valid.
fn choose<T: Copy>(name: &str, v: &str, choices: &[(&str, T)]) -> Result<T, String> {
    let t = v.trim();
    choices
        .iter()
        .find(|c| c.0.eq_ignore_ascii_case(t))
        .map(|c| c.1)
        .ok_or_else(|| {
            let mut names: Vec<&str> = choices.iter().map(|c| c.0).collect();
            names.dedup();
            format!("{name}=\"{t}\": expected one of {}", names.join(", "))
        })
}

const ENCROACHMENTS: &[(&str, Encroachment)] = &[
    ("circles", Encroachment::DiametralCircle),
    ("lenses", Encroachment::DiametralLens),
    ("chew", Encroachment::Chew),
    ("bound-lenses", Encroachment::BoundLens),
    ("open-circles", Encroachment::OpenCircle),
    ("circle", Encroachment::DiametralCircle),
    ("lens", Encroachment::DiametralLens),
];

const QUEUES: &[(&str, QueueOrder)] = &[
    ("buckets", QueueOrder::Buckets),
    ("heap", QueueOrder::Heap),
    ("fifo", QueueOrder::Fifo),
    ("shortest", QueueOrder::Shortest),
];

const INTERIORS: &[(&str, Option<InteriorBound>)] = &[
    ("off", None),
    ("segfree", Some(InteriorBound::SegmentFree)),
    ("radius", Some(InteriorBound::RadiusGuarded)),
    ("none", None),
];

impl std::str::FromStr for Encroachment {
    type Err = String;
    /// `circles`, `lenses` or `chew`.
    fn from_str(s: &str) -> Result<Self, String> {
        choose("encroachment", s, ENCROACHMENTS)
    }
}

impl std::fmt::Display for Encroachment {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Encroachment::DiametralCircle => "circles",
            Encroachment::OpenCircle => "open-circles",
            Encroachment::DiametralLens => "lenses",
            Encroachment::BoundLens => "bound-lenses",
            Encroachment::Chew => "chew",
        })
    }
}

impl std::str::FromStr for QueueOrder {
    type Err = String;
    /// `buckets`, `heap` or `fifo`.
    fn from_str(s: &str) -> Result<Self, String> {
        choose("queue", s, QUEUES)
    }
}

impl std::fmt::Display for QueueOrder {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            QueueOrder::Buckets => "buckets",
            QueueOrder::Shortest => "shortest",
            QueueOrder::Heap => "heap",
            QueueOrder::Fifo => "fifo",
        })
    }
}

impl std::str::FromStr for InteriorBound {
    type Err = String;
    /// `segfree` or `radius`.
    fn from_str(s: &str) -> Result<Self, String> {
        choose("interior", s, &INTERIORS[1..3])?.ok_or_else(|| "interior: off".to_string())
    }
}

impl std::fmt::Display for InteriorBound {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            InteriorBound::SegmentFree => "segfree",
            InteriorBound::RadiusGuarded => "radius",
        })
    }
}

impl std::str::FromStr for TerminatorOptions {
    type Err = String;
    /// `on` (all of A–F), or condition letters with an optional `+edge` (`ACE`, `ABCDEF+edge`);
    /// `none` for no condition at all (every split at a cluster declined).
    fn from_str(s: &str) -> Result<Self, String> {
        match s.trim() {
            "" | "on" | "true" | "yes" | "1" => Ok(TerminatorOptions::default()),
            "none" => TerminatorOptions::parse(""),
            "none+edge" => TerminatorOptions::parse("+edge"),
            t => TerminatorOptions::parse(t).map_err(|e| format!("terminator=\"{t}\": {e}")),
        }
    }
}

impl std::fmt::Display for TerminatorOptions {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let mut l = self.letters();
        if l.is_empty() {
            l = "none".into();
        }
        let edge = self.radius == RadiusRule::ShortestEdge;
        if l == "ABCDEF" && !edge {
            return f.write_str("on");
        }
        if edge {
            l.push_str("+edge");
        }
        f.write_str(&l)
    }
}

/// A boolean in the text form (`true`/`false`, `on`/`off`, `yes`/`no`, `1`/`0`; empty is
/// true); the error names the option.
pub fn flag(name: &str, v: &str) -> Result<bool, String> {
    match v.trim() {
        "" | "1" | "true" | "yes" | "on" => Ok(true),
        "0" | "false" | "no" | "off" => Ok(false),
        x => Err(format!("{name}=\"{x}\": expected true or false")),
    }
}

/// A number in `[lo, hi]` in the text form (a trailing `°` allowed); the error names the
/// option and the range.
pub fn number(name: &str, v: &str, lo: f64, hi: f64) -> Result<f64, String> {
    let x: f64 = v
        .trim()
        .trim_end_matches('°')
        .parse()
        .map_err(|_| format!("{name}=\"{v}\": not a number"))?;
    if !(x.is_finite() && x >= lo && x <= hi) {
        return Err(format!("{name}=\"{v}\": must be between {lo} and {hi}"));
    }
    Ok(x)
}

impl Params {
    /// Can these parameters run? The area bound is a positive number, the angle is between 0
    /// and 60 degrees, and Chew's rule is not combined with the Terminator (§6.4: the
    /// combination may not terminate or leaves arbitrarily skinny triangles, Fig. 31).
    pub fn validate(&self) -> Result<(), crate::pslg::InputError> {
        use crate::pslg::InputError;
        if let Some(a) = self.max_area {
            if a.is_nan() || a <= 0.0 || !a.is_finite() {
                return Err(InputError::BadMaxArea { area: a });
            }
        }
        if self.encroachment == Encroachment::Chew && self.terminator.is_some() {
            return Err(InputError::ChewWithTerminator);
        }
        if self.corner_lop && self.no_steiner != SteinerBan::Off {
            return Err(InputError::NoSteinerWithCornerLop {
                ban: self.no_steiner.to_string(),
            });
        }
        if !(0.0..=60.0).contains(&self.min_angle) {
            return Err(InputError::BadMinAngle {
                angle: self.min_angle,
            });
        }
        if let Some(e) = &self.size {
            crate::field::SizeExpr::parse(e).map_err(|message| InputError::BadSize { message })?;
        }
        if let Some(f) = self.size_floor {
            if !(f.is_finite() && f > 0.0) {
                return Err(InputError::BadSize {
                    message: format!("size-floor {f} is not a positive number"),
                });
            }
        }
        Ok(())
    }

    /// Sets the parameter `name` (one of [`PARAM_NAMES`]; `_` may stand for `-`) from its
    /// text form. Unknown names and values are errors that list the valid ones.
    pub fn set(&mut self, name: &str, value: &str) -> Result<(), String> {
        let key = name.trim().replace('_', "-");
        let v = value.trim();
        match key.as_str() {
            "angle" => self.min_angle = number("angle", v, 0.0, 60.0)?,
            "area" => {
                self.max_area = if v == "none" || v == "off" {
                    None
                } else {
                    let a = number("area", v, 0.0, f64::MAX)?;
                    if a <= 0.0 {
                        return Err(format!("area=\"{v}\": must be positive (or none)"));
                    }
                    Some(a)
                }
            }
            "encroachment" => self.encroachment = v.parse()?,
            "terminator" => self.terminator = TerminatorOptions::parse_setting(v)?,
            "shells" => self.shells = flag("shells", v)?,
            "range-restricted" => self.range_restricted = flag("range-restricted", v)?,
            "offcenter" => self.offcenter = flag("offcenter", v)?,
            "corner-lop" => self.corner_lop = flag("corner-lop", v)?,
            "mpw" => self.mpw = flag("mpw", v)?,
            "local-shells" => self.local_shells = flag("local-shells", v)?,
            "presplit" => self.presplit = flag("presplit", v)?,
            "wide-apices" => self.wide_apices = flag("wide-apices", v)?,
            "coarsen" => self.coarsen = flag("coarsen", v)?,
            "no-steiner" => self.no_steiner = v.parse()?,
            "queue" => self.queue = v.parse()?,
            "interior" => self.interior = choose("interior", v, INTERIORS)?,
            "budget" => {
                self.max_steiner = if v == "none" {
                    None
                } else {
                    Some(number("budget", v, 0.0, 1e15)? as usize)
                }
            }
            "convex-hull" => self.convex_hull = flag("convex-hull", v)?,
            "size" => {
                self.size = if v.is_empty() || v == "none" {
                    None
                } else {
                    crate::field::SizeExpr::parse(v)?;
                    Some(v.to_string())
                }
            }
            "size-floor" => {
                self.size_floor = if v == "auto" || v == "none" {
                    None
                } else {
                    let f = number("size-floor", v, 0.0, f64::MAX)?;
                    if f <= 0.0 {
                        return Err(format!("size-floor=\"{v}\": must be positive (or auto)"));
                    }
                    Some(f)
                }
            }
            "holes" => {
                self.holes_auto = match v {
                    "auto" => true,
                    "given" | "file" => false,
                    _ => {
                        return Err(format!(
                    "holes=\"{v}\": auto (found by nesting) or given (the hole points as written)"
                ))
                    }
                }
            }
            _ => {
                return Err(format!(
                    "unknown parameter \"{name}\" (the parameters are {})",
                    PARAM_NAMES.join(", ")
                ))
            }
        }
        Ok(())
    }

    /// The parameters in their text form: `angle` and `encroachment` always, the others when
    /// they differ from their default. [`Params::set`] on each pair, starting from the
    /// default, gives these parameters back.
    pub fn pairs(&self) -> Vec<(&'static str, String)> {
        let d = Params::default();
        let mut o: Vec<(&'static str, String)> = vec![("angle", format!("{}", self.min_angle))];
        if let Some(a) = self.max_area {
            o.push(("area", format!("{a}")));
        }
        o.push(("encroachment", self.encroachment.to_string()));
        if let Some(t) = self.terminator {
            o.push(("terminator", t.to_string()));
        }
        for (k, on) in [
            ("shells", self.shells),
            ("range-restricted", self.range_restricted),
            ("offcenter", self.offcenter),
            ("corner-lop", self.corner_lop),
            ("mpw", self.mpw),
            ("local-shells", self.local_shells),
            ("presplit", self.presplit),
            ("wide-apices", self.wide_apices),
            ("coarsen", self.coarsen),
        ] {
            if on {
                o.push((k, "true".into()));
            }
        }
        if self.no_steiner != d.no_steiner {
            o.push(("no-steiner", self.no_steiner.to_string()));
        }
        if self.queue != d.queue {
            o.push(("queue", self.queue.to_string()));
        }
        if let Some(i) = self.interior {
            o.push(("interior", i.to_string()));
        }
        match self.max_steiner {
            Some(b) => o.push(("budget", b.to_string())),
            None => o.push(("budget", "none".into())),
        }
        if self.convex_hull {
            o.push(("convex-hull", "true".into()));
        }
        if let Some(e) = &self.size {
            o.push(("size", e.clone()));
        }
        if let Some(f) = self.size_floor {
            o.push(("size-floor", format!("{f}")));
        }
        if self.holes_auto {
            o.push(("holes", "auto".into()));
        }
        o
    }
}
