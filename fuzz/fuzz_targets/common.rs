#![allow(dead_code)]
//! Shared input shapes of the fuzz targets.
use arbitrary::Arbitrary;
use refinery_engine::{
    Encroachment, InteriorBound, Params, Point, Pslg, QueueOrder, RadiusRule, SteinerBan,
    TerminatorOptions,
};

#[derive(Arbitrary, Debug)]
pub struct FuzzPslg {
    pub scale_exp: i8,
    pub points: Vec<(i16, i16)>,
    pub raw: Vec<(f64, f64)>,
    pub segments: Vec<(u8, u8)>,
    pub holes: Vec<(i16, i16)>,
    pub boxed: bool,
}

impl FuzzPslg {
    pub fn pslg(&self) -> Pslg {
        let s = 10f64.powi((self.scale_exp as i32).clamp(-12, 12));
        let mut p = Pslg::default();
        for &(x, y) in self.points.iter().take(300) {
            p.vertices.push(Point::new(x as f64 * s, y as f64 * s));
        }
        for &(x, y) in self.raw.iter().take(8) {
            p.vertices.push(Point::new(x, y));
        }
        if self.boxed {
            let m = 40000.0 * s;
            p.add_polygon(&[
                Point::new(-m, -m),
                Point::new(m, -m),
                Point::new(m, m),
                Point::new(-m, m),
            ]);
        }
        let n = p.vertices.len().max(1);
        for &(a, b) in self.segments.iter().take(300) {
            p.segments.push([a as usize % (n + 2), b as usize % (n + 2)]);
        }
        for &(x, y) in self.holes.iter().take(4) {
            p.holes.push(Point::new(x as f64 * s, y as f64 * s));
        }
        p
    }
}

#[derive(Arbitrary, Debug)]
pub struct FuzzParams {
    pub angle: u8,
    pub area_exp: Option<i8>,
    pub rule: u8,
    pub terminator: Option<u8>,
    pub flags: u8,
    pub queue: u8,
}

impl FuzzParams {
    pub fn params(&self, budget: usize) -> Params {
        Params {
            min_angle: (self.angle as f64) * 40.0 / 255.0,
            max_area: self
                .area_exp
                .map(|e| 10f64.powi((e as i32).clamp(-14, 6))),
            encroachment: [
                Encroachment::DiametralCircle,
                Encroachment::DiametralLens,
                Encroachment::Chew,
                Encroachment::BoundLens,
                Encroachment::OpenCircle,
            ][self.rule as usize % 5],
            queue: [
                QueueOrder::Fifo,
                QueueOrder::Heap,
                QueueOrder::Buckets,
                QueueOrder::Shortest,
            ][self.queue as usize % 4],
            max_steiner: Some(budget),
            convex_hull: self.flags & 1 != 0,
            keep_exterior: false,
            shells: self.flags & 2 != 0,
            terminator: self.terminator.map(|b| TerminatorOptions {
                a: b & 1 != 0,
                b: b & 2 != 0,
                c: b & 4 != 0,
                d: b & 8 != 0,
                e: b & 16 != 0,
                f: b & 32 != 0,
                radius: if b & 64 != 0 {
                    RadiusRule::ShortestEdge
                } else {
                    RadiusRule::Grandparent
                },
            }),
            range_restricted: self.flags & 4 != 0,
            interior: match (self.flags >> 3) & 3 {
                1 => Some(InteriorBound::SegmentFree),
                2 => Some(InteriorBound::RadiusGuarded),
                _ => None,
            },
            corner_lop: self.flags & 32 != 0,
            offcenter: self.flags & 64 != 0,
            mpw: self.flags & 128 != 0,
            // The queue byte's high bit (the queue uses its low two bits).
            local_shells: self.queue & 128 != 0,
            // Bit 2 of the queue byte.
            presplit: self.queue & 4 != 0,
            // Bits 3 and 4: wide apices, holes by nesting.
            wide_apices: self.queue & 8 != 0,
            holes_auto: self.queue & 16 != 0,
            // The angle byte's low bit (a 0.16° step of the bound).
            coarsen: self.angle & 1 != 0,
            size: None,
            size_floor: None,
            // Bits 5 and 6 of the queue byte: -Y / -YY (never with corner-lopping).
            no_steiner: match (self.queue >> 5) & 3 {
                _ if self.flags & 32 != 0 => SteinerBan::Off,
                1 => SteinerBan::Boundary,
                2 => SteinerBan::Segments,
                _ => SteinerBan::Off,
            },
        }
    }
}

/// libfuzzer-sys's panic hook aborts on every panic, even one the engine catches: spade's
/// internal assertions on near-degenerate input are caught in `build::cdt_of` and become an
/// `InputError`. The default hook lets those be; a panic that escapes the engine still
/// aborts the run (libfuzzer-sys catches the unwinding out of the target and aborts).
pub fn let_caught_panics_be() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        let _ = std::panic::take_hook();
    });
}
