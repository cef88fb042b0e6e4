//! Whether an answer that is off is right to the digits it was typed with:
//! `0.810 e^(-t) - 0.476 e^(-2t)` for 17/21 e^(−t) − 10/21 e^(−2t) has
//! every constant right to three digits, and fails the 0.1% tolerance only
//! because three digits are too few. Telling such a student to "fix the
//! constants from the initial values" is untrue; telling them to keep more
//! digits is not.
//!
//! A decimal typed with a point (`0.810`, `2.919`) is taken to stand for
//! any value within half a unit of its last digit; integers, fractions and
//! names are exact. The answer is *right to its digits* when some values of
//! its decimals within those bounds make it pass every check of the draw
//! (x(0), x'(0), the agreement at the student's points and the residual):
//! such values are searched for (Gauss–Newton from the typed values, each
//! kept within its bounds) and, when found, the answer is evaluated with
//! them, so the claim is never made from a linearisation alone. A wrong
//! term (`cos(2t) + 1e-6 t^3`) has no such values: no number's rounding
//! explains it.

use super::{Draw, PreparedAnswer};
use crate::check::number::{round_significant, significant_digits};
use crate::check::Feedback;
use crate::symbolic::compile::{Program, Scratch};

/// At most this many decimals are moved in the search: each costs two
/// evaluations of the answer at every point per step.
const MAX_FREE: usize = 8;
/// Gauss–Newton steps.
const STEPS: usize = 4;
/// The search is skipped for programs longer than this, so that the
/// feedback of a huge answer costs no more than its check.
const MAX_PROGRAM: usize = 4096;

/// Whether the digits of a wrong answer explain why it is off.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) enum Digits {
    /// They do: it is right to them.
    Explain(RightToItsDigits),
    /// They do not: no values its decimals stand for make it right (or it
    /// has no decimal).
    DoNotExplain,
    /// Not looked at: too many decimals, or too long an answer.
    Unchecked,
}

/// An answer right to the digits it was typed with.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct RightToItsDigits {
    /// The fewest significant digits among its decimals that had to move.
    pub digits: usize,
    /// The fewest significant digits (of every such decimal) that pass,
    /// when 15 or fewer do.
    pub needed: Option<usize>,
}

impl RightToItsDigits {
    /// What the student is told.
    pub(super) fn feedback(self) -> Feedback {
        Feedback::RoundedConstants {
            digits: self.digits,
            needed: self.needed,
        }
    }
}

/// The significant digits of each slot of an answer typed as `text` with
/// `numbers` in its slots, 0 for a slot that is exact (no decimal of the
/// text with a point has its value). Empty when no slot is a decimal.
pub(super) fn slot_digits(text: &str, numbers: &[f64]) -> Vec<u8> {
    let decimals = decimals(text);
    if decimals.is_empty() {
        return Vec::new();
    }
    let digits: Vec<u8> = numbers
        .iter()
        .map(|&n| {
            // Equal numbers share a slot: the decimal with the most digits
            // decides (the narrower bounds).
            decimals
                .iter()
                .filter(|(value, _)| (value - n.abs()).abs() <= 1e-14 * value.abs())
                .map(|&(_, d)| d)
                .max()
                .unwrap_or(0)
        })
        .collect();
    if digits.iter().all(|&d| d == 0) {
        Vec::new()
    } else {
        digits
    }
}

/// The decimals of `text` typed with a point, and their significant digits:
/// a run of digits with one point (and an exponent) that does not continue a
/// name (`C1`, `x0`).
fn decimals(text: &str) -> Vec<(f64, u8)> {
    let bytes = text.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i < bytes.len() {
        let b = bytes[i];
        let starts =
            b.is_ascii_digit() || (b == b'.' && bytes.get(i + 1).is_some_and(u8::is_ascii_digit));
        let in_name = i > 0 && (bytes[i - 1].is_ascii_alphanumeric() || bytes[i - 1] == b'_');
        if !starts || in_name {
            i += 1;
            continue;
        }
        let start = i;
        let mut point = false;
        while i < bytes.len() && (bytes[i].is_ascii_digit() || (bytes[i] == b'.' && !point)) {
            point |= bytes[i] == b'.';
            i += 1;
        }
        // An exponent, `e-3` or `E5`, only when digits follow it.
        if i < bytes.len() && (bytes[i] == b'e' || bytes[i] == b'E') {
            let mut j = i + 1;
            if j < bytes.len() && (bytes[j] == b'-' || bytes[j] == b'+') {
                j += 1;
            }
            if j < bytes.len() && bytes[j].is_ascii_digit() {
                while j < bytes.len() && bytes[j].is_ascii_digit() {
                    j += 1;
                }
                i = j;
            }
        }
        let literal = &text[start..i];
        if !point {
            continue;
        }
        if let (Ok(value), Some(digits)) = (literal.parse::<f64>(), significant_digits(literal)) {
            if value.is_finite() && value != 0.0 {
                out.push((value, digits.min(u8::MAX as usize) as u8));
            }
        }
    }
    out
}

/// Half a unit of the last of `digits` significant digits of `v`.
fn half_unit(v: f64, digits: u8) -> f64 {
    0.5 * 10f64.powi(v.abs().log10().floor() as i32 + 1 - i32::from(digits))
}

/// Whether `answer`, off in `draw` at the student's `times` (where the
/// reference is `reference`), is right to the digits it was typed with; see
/// the module's documentation.
pub(super) fn explained_by_digits(
    answer: &PreparedAnswer,
    draw: &Draw,
    times: &[f64],
    reference: &[f64],
    tolerance: f64,
) -> Digits {
    let motion = &answer.programs.motion;
    let digits = answer.digits();
    let free: Vec<usize> = (0..digits.len()).filter(|&i| digits[i] > 0).collect();
    if free.is_empty() {
        return Digits::DoNotExplain;
    }
    if free.len() > MAX_FREE || motion.len() > MAX_PROGRAM {
        return Digits::Unchecked;
    }
    match right_to_its_digits(answer, draw, times, reference, tolerance, &free) {
        Some(right) => Digits::Explain(right),
        None => Digits::DoNotExplain,
    }
}

fn right_to_its_digits(
    answer: &PreparedAnswer,
    draw: &Draw,
    times: &[f64],
    reference: &[f64],
    tolerance: f64,
    free: &[usize],
) -> Option<RightToItsDigits> {
    let motion = &answer.programs.motion;
    let half: Vec<f64> = free
        .iter()
        .map(|&i| half_unit(answer.numbers[i], answer.digits()[i]))
        .collect();
    let mut judge = Judge {
        motion,
        scratch: motion.new_stack(),
        args: Vec::new(),
        draw,
        times,
        reference,
    };
    let at = |u: &[f64]| -> Vec<f64> {
        let mut numbers = answer.numbers.clone();
        for ((&i, &h), &ui) in free.iter().zip(&half).zip(u) {
            numbers[i] += ui * h;
        }
        numbers
    };
    // The columns of the misfit's Jacobian at `u`, per half unit of each
    // decimal (central differences).
    let jacobian = |judge: &mut Judge, u: &[f64]| -> Option<Vec<Vec<f64>>> {
        (0..free.len())
            .map(|k| {
                let mut up = u.to_vec();
                let mut down = u.to_vec();
                up[k] += 0.5;
                down[k] -= 0.5;
                let (hi, lo) = (judge.misfit(&at(&up))?, judge.misfit(&at(&down))?);
                Some(hi.iter().zip(&lo).map(|(a, b)| a - b).collect())
            })
            .collect()
    };
    // First, cheaply, whether the largest miss is within reach at all: at
    // t = 0 and at the worst point, what moving every decimal within its
    // bounds can change (twice the linear estimate, for the curvature) must
    // cover the miss beyond the tolerance. Most wrong answers (a sine for a
    // cosine, a factor of 0.2, a missing term) stop here.
    let r = judge.misfit(&answer.numbers)?;
    let worst = (2..r.len()).max_by(|&a, &b| r[a].abs().total_cmp(&r[b].abs()));
    let k = worst.map_or(0, |w| w - 2);
    let mut near = Judge {
        times: times.get(k..=k).unwrap_or(&[]),
        reference: reference.get(k..=k).unwrap_or(&[]),
        scratch: motion.new_stack(),
        args: Vec::new(),
        ..judge
    };
    let (r_near, columns) = (
        near.misfit(&answer.numbers)?,
        jacobian(&mut near, &vec![0.0; free.len()])?,
    );
    for (row, miss) in r_near.iter().enumerate() {
        let reach: f64 = columns.iter().map(|c| c[row].abs()).sum();
        if miss.abs() > tolerance + 2.0 * reach {
            return None;
        }
    }
    // Gauss–Newton in units of each decimal's half unit, kept in [−1, 1].
    let mut u = vec![0.0; free.len()];
    for _ in 0..STEPS {
        let r = judge.misfit(&at(&u))?;
        let columns = jacobian(&mut judge, &u)?;
        let step = least_squares(&columns, &r)?;
        let mut moved = false;
        for (ui, si) in u.iter_mut().zip(&step) {
            let next = (*ui - si).clamp(-1.0, 1.0);
            moved |= (next - *ui).abs() > 1e-9;
            *ui = next;
        }
        if !moved {
            break;
        }
    }
    let witness = at(&u);
    if !judge.passes(&witness, tolerance) {
        return None;
    }
    let digits = free.iter().map(|&i| answer.digits()[i]).min()? as usize;
    let needed = (digits + 1..=15).find(|&d| {
        let mut rounded = witness.clone();
        for &i in free {
            rounded[i] = round_significant(witness[i], d);
        }
        judge.passes(&rounded, tolerance)
    });
    Some(RightToItsDigits { digits, needed })
}

/// The answer with other numbers in its slots, against one draw.
struct Judge<'a> {
    motion: &'a Program,
    scratch: Scratch,
    args: Vec<f64>,
    draw: &'a Draw,
    times: &'a [f64],
    reference: &'a [f64],
}

impl Judge<'_> {
    /// x, x', x'' at `t` with `numbers` in the slots.
    fn eval(&mut self, t: f64, numbers: &[f64]) -> [f64; 3] {
        self.args.clear();
        self.args.push(t);
        self.args.extend_from_slice(&self.draw.values);
        self.args.extend_from_slice(numbers);
        let mut out = [f64::NAN; 3];
        self.motion
            .eval_all_with(&self.args, &mut self.scratch, &mut out);
        out
    }

    /// Each check's miss, relative to what it is judged against: x(0) and
    /// x'(0) against the motion's and the velocity's sizes, then the value
    /// at each point against the motion's size. `None` when any is no
    /// finite number.
    fn misfit(&mut self, numbers: &[f64]) -> Option<Vec<f64>> {
        let draw = self.draw;
        let [x, v, _] = self.eval(0.0, numbers);
        let mut out = Vec::with_capacity(2 + self.times.len());
        out.push((x - draw.x0) / draw.size);
        out.push((v - draw.v0) / draw.velocity_size);
        for (&t, &r) in self.times.iter().zip(self.reference) {
            out.push((self.eval(t, numbers)[0] - r) / draw.size);
        }
        out.iter().all(|m| m.is_finite()).then_some(out)
    }

    /// Whether the answer with `numbers` passes every check: each misfit
    /// within `tolerance`, and the residual at the draw's points.
    fn passes(&mut self, numbers: &[f64], tolerance: f64) -> bool {
        let Some(misfit) = self.misfit(numbers) else {
            return false;
        };
        if misfit.iter().any(|m| m.abs() > tolerance) {
            return false;
        }
        let Some([m, c, k]) = self.draw.ode else {
            return true;
        };
        let (mut worst, mut size) = (0.0f64, 0.0f64);
        for &t in &self.draw.ode_times {
            let [y, yd, ydd] = self.eval(t, numbers);
            let residual = m * ydd + c * yd + k * y;
            if !residual.is_finite() {
                return false;
            }
            worst = worst.max(residual.abs());
            size = size.max((m * ydd).abs() + (c * yd).abs() + (k * y).abs());
        }
        (if size > 0.0 { worst / size } else { worst }) <= tolerance
    }
}

/// The least-squares solution s of Σ_k s_k·columns[k] ≈ r (normal
/// equations, Gaussian elimination with partial pivoting); `None` when they
/// are singular.
fn least_squares(columns: &[Vec<f64>], r: &[f64]) -> Option<Vec<f64>> {
    let n = columns.len();
    let dot = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(x, y)| x * y).sum::<f64>();
    let mut a: Vec<Vec<f64>> = (0..n)
        .map(|i| {
            let mut row: Vec<f64> = (0..n).map(|j| dot(&columns[i], &columns[j])).collect();
            row.push(dot(&columns[i], r));
            row
        })
        .collect();
    // A little ridge, so that a decimal the checks do not see (its column
    // 0) stays where it was typed.
    let trace: f64 = (0..n).map(|i| a[i][i]).sum();
    for (i, row) in a.iter_mut().enumerate() {
        row[i] += 1e-12 * trace.max(f64::MIN_POSITIVE);
    }
    for col in 0..n {
        let pivot = (col..n).max_by(|&p, &q| a[p][col].abs().total_cmp(&a[q][col].abs()))?;
        if a[pivot][col] == 0.0 || !a[pivot][col].is_finite() {
            return None;
        }
        a.swap(col, pivot);
        let (upper, lower) = a.split_at_mut(col + 1);
        let pivot_row = &upper[col];
        for row in lower.iter_mut() {
            let f = row[col] / pivot_row[col];
            for (x, p) in row.iter_mut().zip(pivot_row).skip(col) {
                *x -= f * p;
            }
        }
    }
    let mut s = vec![0.0; n];
    for i in (0..n).rev() {
        let rest: f64 = (i + 1..n).map(|j| a[i][j] * s[j]).sum();
        s[i] = (a[i][n] - rest) / a[i][i];
    }
    s.iter().all(|v| v.is_finite()).then_some(s)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn decimals_with_a_point_are_read_with_their_digits() {
        assert_eq!(
            decimals("0.810 e^(-t) - 0.476 e^(-2t)"),
            [(0.81, 3), (0.476, 3)]
        );
        // Integers, exponents without a point and names' digits are exact.
        assert_eq!(
            decimals("C1 cos(2t) + x0 + 1e-6 t^3 + 2.50e-3"),
            [(0.0025, 3)]
        );
        assert_eq!(decimals(".5t"), [(0.5, 1)]);
    }

    #[test]
    fn slots_take_the_digits_of_their_decimal() {
        assert_eq!(
            slot_digits("0.810 e^(-t) - 0.476 e^(-2t)", &[0.81, -0.476, -2.0]),
            [3, 3, 0]
        );
        assert_eq!(
            slot_digits("17/21 e^(-t)", &[17.0 / 21.0]),
            Vec::<u8>::new()
        );
        // Equal decimals share a slot: the longer one's digits.
        assert_eq!(slot_digits("0.5cos(t) + 0.5000sin(t)", &[0.5]), [4]);
    }

    #[test]
    fn least_squares_solves_a_small_system() {
        let s = least_squares(
            &[vec![1.0, 0.0, 1.0], vec![0.0, 2.0, 2.0]],
            &[1.0, 4.0, 5.0],
        )
        .unwrap();
        assert!(
            (s[0] - 1.0).abs() < 1e-9 && (s[1] - 2.0).abs() < 1e-9,
            "{s:?}"
        );
    }
}
