//! Deterministic sample points: a small seeded generator (no global RNG),
//! seeds from names, and time points spread over every time scale of a
//! motion.

/// SplitMix64: a tiny, good-quality, seedable generator.
#[derive(Clone, Debug)]
pub struct Rng {
    state: u64,
}

impl Rng {
    /// A generator from a seed.
    pub fn new(seed: u64) -> Rng {
        Rng { state: seed }
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.state = self.state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// A uniform double in [0, 1).
    pub fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }

    /// A uniform double in [lo, hi).
    pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.unit()
    }
}

/// A seed from a list of names (FNV-1a over the bytes, with separators), so
/// that the same exercise, part and student always give the same points.
pub fn seed_of(parts: &[&str]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for p in parts {
        for b in p.bytes().chain(std::iter::once(0xff)) {
            h ^= u64::from(b);
            h = h.wrapping_mul(0x0100_0000_01b3);
        }
    }
    h
}

/// The time scales of a motion from its characteristic roots: 1/|Re s| for
/// each decaying or growing mode and 2π/|Im s| for an oscillation.
pub fn time_scales(roots: &[num_complex::Complex64]) -> Vec<f64> {
    let mut scales = Vec::new();
    for r in roots {
        if r.re.abs() > 0.0 && r.re.is_finite() {
            scales.push(1.0 / r.re.abs());
        }
        if r.im.abs() > 0.0 && r.im.is_finite() {
            scales.push(2.0 * std::f64::consts::PI / r.im.abs());
        }
    }
    scales.retain(|s| s.is_finite() && *s > 0.0);
    scales.sort_by(f64::total_cmp);
    scales.dedup();
    scales
}

/// How far to look: several periods of the slowest oscillation and long
/// enough for the slowest mode to decay (5 time constants), or `until`.
pub fn horizon(scales: &[f64], roots: &[num_complex::Complex64]) -> f64 {
    let mut end: f64 = 0.0;
    for r in roots {
        if r.im.abs() > 0.0 {
            end = end.max(3.0 * 2.0 * std::f64::consts::PI / r.im.abs());
        }
        if r.re < 0.0 {
            end = end.max(5.0 / r.re.abs());
        } else if r.re > 0.0 {
            // A growing mode: a few of its time constants, no more (the
            // values would overflow long before "the motion settles").
            end = end.max(3.0 / r.re);
        }
    }
    if end == 0.0 {
        end = scales.last().copied().unwrap_or(10.0) * 3.0;
    }
    if !end.is_finite() || end <= 0.0 {
        10.0
    } else {
        end
    }
}

/// Sample times: t = 0, then for every time scale a few points around it
/// (log-uniform within a decade either side), then points uniform over the
/// whole horizon. `count` is the number after t = 0 (at least 8); t = 1 and
/// t = 2 are always among them when they are within the horizon.
pub fn sample_times(scales: &[f64], end: f64, count: usize, rng: &mut Rng) -> Vec<f64> {
    let count = count.max(8);
    let mut times = vec![0.0];
    // t = 1 and t = 2 always: a typed pole or branch point (`1/(t-1)`,
    // `log(t-2)`) sits on a round number, and random points would step over
    // it, finding large but finite values instead of the infinity.
    times.extend([1.0, 2.0].into_iter().filter(|&t| t <= end));
    let per_scale = if scales.is_empty() {
        0
    } else {
        (count / 2) / scales.len().max(1)
    };
    for s in scales {
        for _ in 0..per_scale.max(2) {
            let lo = (s / 10.0).ln();
            let hi = (s * 3.0).min(end).max(s / 5.0).ln();
            let t = rng.range(lo, hi).exp();
            if t.is_finite() && t > 0.0 && t <= end {
                times.push(t);
            }
        }
    }
    while times.len() < count + 1 {
        times.push(rng.range(0.0, end));
    }
    times
}

/// The roots (as numbers, when the coefficients are), the time scales and
/// how far to look, for a solved motion (see [`time_scales`], [`horizon`]).
pub fn motion_span(
    solution: &crate::ode::Solution,
) -> (Vec<num_complex::Complex64>, Vec<f64>, f64) {
    let roots: Vec<num_complex::Complex64> = solution
        .roots
        .iter()
        .flatten()
        .filter_map(|r| r.value)
        .collect();
    let scales = time_scales(&roots);
    let end = horizon(&scales, &roots);
    (roots, scales, end)
}
