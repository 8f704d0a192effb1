//! Forward-mode automatic differentiation: a [`Scalar`] trait over which the compiled
//! model, the propulsion, the atmosphere and the equations of motion are written, with
//! two implementations: `f64` (the plain evaluation, compiled to the same code as before
//! the model was generic) and [`Dual`], a value with a fixed-width tangent vector (one
//! lane per differentiated input), which carries the exact first derivatives through one
//! evaluation.
//!
//! Non-smooth operations differentiate by branch: `abs`, `min`, `max`, `clamp`, `ifthen`
//! and switches take the derivative of the branch the value takes; comparisons,
//! `floor`, `ceil`, `round`, `sign` and integer operators have derivative zero. Exactly
//! on a kink (`abs` at 0, a `min`/`max` tie, a value on a `clamp` bound) the derivative
//! is the mean of the two one-sided ones, the limit central differences converge to.
//! Tables are piecewise linear and give the slope of the cell the key lies in, and on a
//! breakpoint the mean of the slopes on either side
//! ([`crate::model::table::Table::lookup_grad`] says why: a symmetric trim sits on the
//! β = 0 breakpoints). An `ifthen` whose condition is a comparison met with equality
//! (`x > 0` at x = 0, as FCS `aerosurface_scale` compiles) between branches of equal
//! value is on a kink too and gets the mean of the branches' derivatives; otherwise
//! conditions are discrete and the derivative is the selected branch's.
//!
//! The mean rule is not compositional (sign(x)·f(|x|) at x = 0 is odd with slope f′(0),
//! but the means give 0), so every kink or jump met exactly at the point also records the
//! [`Tangent`] lanes that move across it ([`take_kinks`]); the linearisation takes those
//! columns by finite differences, or, where only kinks (no jumps) lie on the point, by
//! a one-sided evaluation ([`OneSided`]): each lane takes, at every kink, the branch
//! its own direction moves into, so that a lane seeded +e and one seeded −e give the
//! two one-sided directional derivatives exactly, compositions included, and their
//! half difference is the limit central differences converge to.

use std::fmt::Debug;
use std::ops::{Add, Div, Mul, Neg, Sub};

/// A real number that may carry derivatives: `f64`, or a [`Dual`].
///
/// Every operation keeps the value bit for bit what the same `f64` code computes; the
/// tangent follows by the chain rule. Branches in generic code test [`Scalar::re`].
pub trait Scalar:
    Copy
    + Debug
    + PartialEq
    + Default
    + Send
    + Sync
    + 'static
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + Add<f64, Output = Self>
    + Sub<f64, Output = Self>
    + Mul<f64, Output = Self>
    + Div<f64, Output = Self>
{
    /// Whether this type carries a tangent (false for `f64`: generic code skips the
    /// derivative-only work).
    const TANGENT: bool;
    /// A constant (zero tangent).
    fn cst(v: f64) -> Self;
    /// The input `v` on tangent lane `l` (a constant for `f64` or a lane out of range).
    fn lane(v: f64, l: usize) -> Self;
    /// The value.
    fn re(self) -> f64;
    /// The same tangent with the value replaced by `v`.
    fn with_re(self, v: f64) -> Self;
    /// `f(self)` given its value `f` and derivative `df` at `self.re()`.
    fn chain(self, f: f64, df: f64) -> Self;
    /// `f(keys)` given its value and gradient at the keys' values (`grad.len() ==
    /// keys.len()`).
    fn chain_n(f: f64, grad: &[f64], keys: &[Self]) -> Self;
    /// Sine.
    fn sin(self) -> Self;
    /// Cosine.
    fn cos(self) -> Self;
    /// Tangent.
    fn tan(self) -> Self;
    /// Arcsine.
    fn asin(self) -> Self;
    /// Arccosine.
    fn acos(self) -> Self;
    /// Arctangent.
    fn atan(self) -> Self;
    /// Four-quadrant arctangent of `self / x`.
    fn atan2(self, x: Self) -> Self;
    /// Exponential.
    fn exp(self) -> Self;
    /// Natural logarithm.
    fn ln(self) -> Self;
    /// Base-10 logarithm.
    fn log10(self) -> Self;
    /// Base-2 logarithm.
    fn log2(self) -> Self;
    /// Square root.
    fn sqrt(self) -> Self;
    /// `self` to the power `y`.
    fn powf(self, y: Self) -> Self;
    /// `self` to a constant power.
    fn powc(self, y: f64) -> Self;
    /// `self` to an integer power.
    fn powi(self, n: i32) -> Self;
    /// Remainder of `self / y` (as `%`), derivative `dx − trunc(x/y)·dy`.
    fn fmod(self, y: Self) -> Self;
    /// `self`'s value with the mean of the two tangents on the lanes where `along`'s
    /// tangent is not zero, and `self`'s elsewhere: the derivative on a kink between two
    /// branches of equal value, where `along` (the switching function) moves the point
    /// across the kink.
    fn mean_tangent(self, o: Self, along: Self) -> Self;
    /// Record that the evaluation met a kink or jump at `self`'s value: the lanes along
    /// which `self` moves are not differentiable there ([`take_kinks`]).
    fn mark_kink(self) {}
    /// [`Scalar::mark_kink`] for a kink whose result is the same whichever side each lane
    /// takes (a switch between branches equal in value and in every tangent): on
    /// [`Wide`] numbers a key that moves along the further lanes is kept whole
    /// ([`drain_wide_kinks`]) for the caller to record once it knows those lanes' share
    /// ([`record_kink_tangent`]), and is no coupling ([`take_wide_coupled`]).
    fn mark_kink_linear(self) {
        self.mark_kink();
    }
    /// Record that the evaluation met a jump (a discontinuity) at `self`'s value: a kink
    /// for [`take_kinks`], and for [`take_jumps`] a lane no one-sided derivative serves.
    fn mark_jump(self) {
        self.mark_kink();
    }
    /// The value `f` of a piecewise-linear function of `keys` on a breakpoint, whose
    /// slopes are `left` below and `right` above it in each key: the mean slopes, or in a
    /// [`OneSided`] evaluation, per lane the slope on the side that lane moves each key to.
    fn chain_n_sided(f: f64, left: &[f64], right: &[f64], keys: &[Self]) -> Self {
        chain_mean(f, left, right, keys)
    }
    /// A switch between branches `b` and `c` of equal value on its kink, where the
    /// switching function `along` is zero: `b` is taken where `along` > 0 if `pos_b`, and
    /// where `along` < 0 if `neg_b` (else `c`); `sel_b` says whether `b` is the branch
    /// taken at the point.
    /// The mean of the two branches' derivatives along the lanes that move `along`
    /// ([`Scalar::mean_tangent`]), or in a [`OneSided`] evaluation the branch each lane
    /// moves into.
    fn switch_sided(
        b: Self,
        c: Self,
        sel_b: bool,
        along: Self,
        _pos_b: bool,
        _neg_b: bool,
    ) -> Self {
        let (sel, other) = if sel_b { (b, c) } else { (c, b) };
        sel.mean_tangent(other, along)
    }
    /// |self|, by branch (derivative +1 at 0).
    #[inline]
    fn abs(self) -> Self {
        if self.re() < 0.0 { -self } else { self }
    }
    /// The smaller, by branch (`self` on a tie).
    #[inline]
    fn min_s(self, y: Self) -> Self {
        if y.re() < self.re() { y } else { self }
    }
    /// The larger, by branch (`self` on a tie).
    #[inline]
    fn max_s(self, y: Self) -> Self {
        if y.re() > self.re() { y } else { self }
    }
    /// `self` clamped to [lo, hi] (lo ≤ hi), by branch.
    #[inline]
    fn clamp_s(self, lo: Self, hi: Self) -> Self {
        if self.re() < lo.re() {
            lo
        } else if self.re() > hi.re() {
            hi
        } else {
            self
        }
    }
}

impl Scalar for f64 {
    const TANGENT: bool = false;
    #[inline]
    fn cst(v: f64) -> Self {
        v
    }
    #[inline]
    fn lane(v: f64, _l: usize) -> Self {
        v
    }
    #[inline]
    fn re(self) -> f64 {
        self
    }
    #[inline]
    fn with_re(self, v: f64) -> Self {
        v
    }
    #[inline]
    fn chain(self, f: f64, _df: f64) -> Self {
        f
    }
    #[inline]
    fn chain_n(f: f64, _grad: &[f64], _keys: &[Self]) -> Self {
        f
    }
    #[inline]
    fn sin(self) -> Self {
        f64::sin(self)
    }
    #[inline]
    fn cos(self) -> Self {
        f64::cos(self)
    }
    #[inline]
    fn tan(self) -> Self {
        f64::tan(self)
    }
    #[inline]
    fn asin(self) -> Self {
        f64::asin(self)
    }
    #[inline]
    fn acos(self) -> Self {
        f64::acos(self)
    }
    #[inline]
    fn atan(self) -> Self {
        f64::atan(self)
    }
    #[inline]
    fn atan2(self, x: Self) -> Self {
        f64::atan2(self, x)
    }
    #[inline]
    fn exp(self) -> Self {
        f64::exp(self)
    }
    #[inline]
    fn ln(self) -> Self {
        f64::ln(self)
    }
    #[inline]
    fn log10(self) -> Self {
        f64::log10(self)
    }
    #[inline]
    fn log2(self) -> Self {
        f64::log2(self)
    }
    #[inline]
    fn sqrt(self) -> Self {
        f64::sqrt(self)
    }
    #[inline]
    fn powf(self, y: Self) -> Self {
        f64::powf(self, y)
    }
    #[inline]
    fn powc(self, y: f64) -> Self {
        f64::powf(self, y)
    }
    #[inline]
    fn powi(self, n: i32) -> Self {
        f64::powi(self, n)
    }
    #[inline]
    fn fmod(self, y: Self) -> Self {
        self % y
    }
    #[inline]
    fn mean_tangent(self, _o: Self, _along: Self) -> Self {
        self
    }
    #[inline]
    fn abs(self) -> Self {
        f64::abs(self)
    }
}

/// Number of tangent lanes of [`Tangent`]: the twelve scalars of an
/// [`crate::model::AirState`] (altitude, u v w, p q r, α̇, β̇, φ θ ψ) and four controls
/// (elevator, aileron, rudder, throttle); see [`lane`].
pub const LANES: usize = 16;

/// The dual number the model's exact Jacobian is taken with.
pub type Tangent = Dual<LANES>;

/// Lanes of [`Narrow`]: one per trim unknown (at most eight), for the trim's
/// Levenberg–Marquardt Jacobian, which needs the derivatives along the unknowns only.
pub const NARROW_LANES: usize = 8;

/// A dual number with a lane per direction of the caller's choosing (the trim's
/// unknowns), half a [`Tangent`]'s width: a steady pass costs less on it. Its kinks are
/// recorded by direction ([`take_kinks`]: bit i for lane i) without their keys (the
/// record of keys is then incomplete); callers take its record apart
/// ([`take_record`], [`merge_record`]).
pub type Narrow = Dual<NARROW_LANES>;

/// Lanes past a [`Tangent`]'s in a [`Wide`] dual number: one per acceleration an FCS
/// reads (pilot load factors and the like), fed to the model as an input of its own, so
/// that one pass gives the derivatives with respect to the accelerations as well as to
/// the [`Tangent`] lanes (the fixed point's derivative then follows by the implicit
/// function theorem: `crate::model`'s compiled evaluation).
pub const ACCEL_LANES: usize = 4;

/// Width of [`Wide`]: [`LANES`] then [`ACCEL_LANES`].
pub const WIDE_LANES: usize = LANES + ACCEL_LANES;

/// A [`Tangent`]'s lanes and [`ACCEL_LANES`] more. The kink and jump records keep the
/// [`Tangent`] lanes only; a kink whose key moves along one of the further lanes, or a
/// switch between branches that differ along them, is recorded apart
/// ([`take_wide_coupled`]), as there a lane's one-sided (or mean-rule) choice depends on
/// the part of its tangent that the further lanes stand for.
pub type Wide = Dual<WIDE_LANES>;

impl Tangent {
    /// The same value and lanes as a [`Wide`] number, its further lanes zero.
    pub fn widen(self) -> Wide {
        let mut d = [0.0; WIDE_LANES];
        d[..LANES].copy_from_slice(&self.d);
        Dual { v: self.v, d }
    }
}

/// The lane of each differentiated input in a [`Tangent`].
pub mod lane {
    /// Geometric altitude, m.
    pub const H: usize = 0;
    /// Air-relative body velocity u, v, w (m/s): lanes 1, 2, 3.
    pub const UVW: usize = 1;
    /// Body rates p, q, r (rad/s): lanes 4, 5, 6.
    pub const PQR: usize = 4;
    /// α̇, rad/s.
    pub const ALPHA_DOT: usize = 7;
    /// β̇, rad/s.
    pub const BETA_DOT: usize = 8;
    /// Euler angles φ, θ, ψ (rad): lanes 9, 10, 11.
    pub const EULER: usize = 9;
    /// Elevator command.
    pub const ELEVATOR: usize = 12;
    /// Aileron command.
    pub const AILERON: usize = 13;
    /// Rudder command.
    pub const RUDDER: usize = 14;
    /// Throttle command, the same on every running engine.
    pub const THROTTLE: usize = 15;
}

thread_local! {
    static KINKS: std::cell::Cell<u32> = const { std::cell::Cell::new(0) };
    static JUMPS: std::cell::Cell<u32> = const { std::cell::Cell::new(0) };
    static ONE_SIDED: std::cell::Cell<bool> = const { std::cell::Cell::new(false) };
    static KINK_KEYS: std::cell::RefCell<KinkKeys> =
        const { std::cell::RefCell::new(KinkKeys { keys: Vec::new(), complete: true }) };
    static WIDE_COUPLED: std::cell::Cell<bool> = const { std::cell::Cell::new(false) };
    static WIDE_KINKS: std::cell::RefCell<Vec<[f64; WIDE_LANES]>> =
        const { std::cell::RefCell::new(Vec::new()) };
}

/// Whether two tangents are equal on every lane (as numbers: 0 and -0 alike, NaN unlike).
#[allow(clippy::float_cmp)] // the same tangent, not a nearby one
fn same_lanes<const N: usize>(a: &[f64; N], b: &[f64; N]) -> bool {
    a.iter().zip(b).all(|(x, y)| x == y)
}

/// Hand each key [`Scalar::mark_kink_linear`] kept whole since the last call to `f`, and
/// forget them.
pub fn drain_wide_kinks(mut f: impl FnMut(&[f64; WIDE_LANES])) {
    WIDE_KINKS.with(|c| {
        let mut k = c.borrow_mut();
        for t in k.iter() {
            f(t);
        }
        k.clear();
    });
}

/// Record a kink whose key has the [`Tangent`] lanes `t` (as [`Scalar::mark_kink`] on a
/// [`Tangent`] of those lanes): for a key [`drain_wide_kinks`] handed over, with the
/// further lanes' share added.
pub fn record_kink_tangent(t: &[f64; LANES]) {
    let m = t
        .iter()
        .enumerate()
        .fold(0u32, |m, (i, &x)| if x != 0.0 { m | 1 << i } else { m });
    if m != 0 {
        KINKS.with(|c| c.set(c.get() | m));
        record_kink_key(t);
    }
}

/// Whether an evaluation on [`Wide`] numbers on this thread met, since the last call, a
/// kink or jump whose key moves along a lane past the [`Tangent`] ones (but for a switch
/// whose branches are equal in every tangent: [`Scalar::mark_kink_linear`]), or a switch
/// on its kink whose branches differ along one; and reset. Where none did, each [`Tangent`]
/// lane's branches are those its total tangent (with the further lanes' share added)
/// takes.
pub fn take_wide_coupled() -> bool {
    WIDE_COUPLED.with(|c| c.replace(false))
}

/// Record a coupling for [`take_wide_coupled`] when any of `d`'s lanes past the
/// [`Tangent`] ones is not zero.
fn note_wide(d: &[f64]) {
    if d.iter().skip(LANES).any(|&x| x != 0.0) {
        WIDE_COUPLED.with(|c| c.set(true));
    }
}

/// Everything [`take_kinks`], [`take_kink_keys`] and [`take_jumps`] return, taken at once
/// ([`take_record`]) so that an evaluation's record can be kept apart and added back
/// ([`merge_record`]).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct KinkRecord {
    kinks: u32,
    jumps: u32,
    keys: KinkKeys,
}

/// The whole kink and jump record since the last take, and reset.
pub fn take_record() -> KinkRecord {
    let keys = take_kink_keys();
    KinkRecord {
        kinks: KINKS.with(|c| c.replace(0)),
        jumps: take_jumps(),
        keys,
    }
}

/// Add a record taken by [`take_record`] to the current one.
pub fn merge_record(r: KinkRecord) {
    KINKS.with(|c| c.set(c.get() | r.kinks));
    JUMPS.with(|c| c.set(c.get() | r.jumps));
    if !r.keys.complete {
        KINK_KEYS.with(|c| c.borrow_mut().complete = false);
    }
    for k in &r.keys.keys {
        record_kink_key(k);
    }
}

/// At most this many distinct kinked keys' tangents are kept ([`take_kink_keys`]); past
/// it the record is incomplete.
const KEPT_KINK_KEYS: usize = 32;

/// The tangents (one per [`Tangent`] lane) of the keys that met a kink or a jump in the
/// evaluations on this thread since the record was last taken ([`take_kink_keys`]): what
/// [`take_kinks`]' lane mask is the union of, kept whole so that a caller can tell a
/// direction along which no kinked key moves (a change of α at constant airspeed leaves
/// a Mach breakpoint where it is).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct KinkKeys {
    keys: Vec<[f64; LANES]>,
    /// Whether every kink since the last take is in `keys` (false past
    /// [`KEPT_KINK_KEYS`] keys, or after [`restore_kinks`] put back a mask without them).
    complete: bool,
}

impl KinkKeys {
    /// Whether some kinked key moves along the lane direction `d` (tangent·d not zero to
    /// within 1e-12 of the sum of the magnitudes of its terms, the rounding of a key whose
    /// tangent is exactly orthogonal to `d`), or the record is incomplete.
    pub fn moves_along(&self, d: &[f64; LANES]) -> bool {
        !self.complete
            || self.keys.iter().any(|t| {
                let (dot, mag) = t.iter().zip(d).fold((0.0f64, 0.0f64), |(s, m), (a, b)| {
                    (s + a * b, m + (a * b).abs())
                });
                let tol = 1e-12 * mag;
                dot.is_nan() || tol.is_nan() || dot.abs() > tol
            })
    }
}

/// The record of kinked keys ([`KinkKeys`]) since the last call, and reset (with
/// [`take_kinks`], which resets it too).
pub fn take_kink_keys() -> KinkKeys {
    KINK_KEYS.with(|c| {
        std::mem::replace(
            &mut *c.borrow_mut(),
            KinkKeys {
                keys: Vec::new(),
                complete: true,
            },
        )
    })
}

fn record_kink_key(d: &[f64]) {
    KINK_KEYS.with(|c| {
        let mut r = c.borrow_mut();
        if r.keys.iter().any(|k| k.as_slice() == d) {
            return;
        }
        if r.keys.len() >= KEPT_KINK_KEYS || d.len() != LANES {
            r.complete = false;
            return;
        }
        let mut t = [0.0; LANES];
        t.copy_from_slice(d);
        r.keys.push(t);
    });
}

/// [`Scalar::chain_n`] with the mean of the slopes `left` and `right` of each key (the
/// derivative on a breakpoint by the mean rule).
fn chain_mean<S: Scalar>(f: f64, left: &[f64], right: &[f64], keys: &[S]) -> S {
    let n = left.len().min(right.len()).min(8);
    let mut g = [0.0f64; 8];
    for i in 0..n {
        g[i] = 0.5 * (left[i] + right[i]);
    }
    S::chain_n(f, &g[..n], keys)
}

/// Add `mask` to the record [`take_kinks`] returns (a caller that took it aside).
pub fn restore_kinks(mask: u32) {
    KINKS.with(|c| c.set(c.get() | mask));
    if mask != 0 {
        // the keys behind the mask are not put back
        KINK_KEYS.with(|c| c.borrow_mut().complete = false);
    }
}

/// The lanes along which the evaluations on this thread met a jump (a discontinuity,
/// not a kink) exactly at the point since the last call, and reset: no one-sided
/// derivative serves them ([`OneSided`]).
pub fn take_jumps() -> u32 {
    JUMPS.with(|c| c.replace(0))
}

/// While alive, dual-number evaluations on this thread differentiate one-sidedly: on a
/// kink (`abs` at 0, a `min`/`max` tie, a value on a `clamp` bound, a table breakpoint,
/// a continuous switch) each lane takes the derivative of the branch its own tangent
/// moves into, instead of the mean of the branches'. A lane seeded with direction +e
/// then carries the one-sided directional derivative f′(x; e), one seeded −e carries
/// f′(x; −e), and (f′(x; e) − f′(x; −e))/2 is the limit central differences converge
/// to, exactly, through any composition of kinks (sign(x)·f(|x|) included). Jumps have
/// no such derivative: they are recorded ([`take_jumps`]) for the caller to difference.
pub struct OneSided(bool);

impl OneSided {
    /// Switch one-sided differentiation on (until dropped).
    pub fn on() -> OneSided {
        OneSided(ONE_SIDED.with(|c| c.replace(true)))
    }
}

impl Drop for OneSided {
    fn drop(&mut self) {
        ONE_SIDED.with(|c| c.set(self.0));
    }
}

fn one_sided() -> bool {
    ONE_SIDED.with(|c| c.get())
}

/// The [`Tangent`] lanes (bit i for lane i) along which the evaluations on this thread
/// met a kink or a jump exactly at the point since the last call, and reset: there the
/// derivative is not defined, and the exact Jacobian's caller takes finite differences
/// for those lanes (`linearise`).
pub fn take_kinks() -> u32 {
    take_kink_keys();
    KINKS.with(|c| c.replace(0))
}

/// A value and its derivatives with respect to `N` inputs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Dual<const N: usize> {
    /// The value.
    pub v: f64,
    /// The derivatives, one per input lane.
    pub d: [f64; N],
}

impl<const N: usize> Default for Dual<N> {
    fn default() -> Self {
        Dual {
            v: 0.0,
            d: [0.0; N],
        }
    }
}

impl<const N: usize> Dual<N> {
    /// The input `v` on lane `lane` (derivative 1 there; a lane out of range gives a
    /// constant).
    pub fn var(v: f64, lane: usize) -> Self {
        let mut d = [0.0; N];
        if let Some(x) = d.get_mut(lane) {
            *x = 1.0;
        }
        Dual { v, d }
    }
    /// The lanes (bit i for lane i) along which `self` moves, for a [`Tangent`]'s width
    /// and a [`Narrow`] one (0 for other widths: the kink and jump records are
    /// [`Tangent`] lanes, or a [`Narrow`] evaluation's directions).
    fn moving_lanes(&self) -> u32 {
        let mut m = 0u32;
        if N >= LANES || N == NARROW_LANES {
            for (i, d) in self.d.iter().enumerate().take(LANES) {
                if *d != 0.0 {
                    m |= 1 << i;
                }
            }
        }
        m
    }
    #[inline]
    fn scale(self, f: f64, k: f64) -> Self {
        Dual {
            v: f,
            d: self.d.map(|x| x * k),
        }
    }
}

impl<const N: usize> Add for Dual<N> {
    type Output = Self;
    #[inline]
    fn add(self, o: Self) -> Self {
        Dual {
            v: self.v + o.v,
            d: std::array::from_fn(|i| self.d[i] + o.d[i]),
        }
    }
}
impl<const N: usize> Sub for Dual<N> {
    type Output = Self;
    #[inline]
    fn sub(self, o: Self) -> Self {
        Dual {
            v: self.v - o.v,
            d: std::array::from_fn(|i| self.d[i] - o.d[i]),
        }
    }
}
impl<const N: usize> Mul for Dual<N> {
    type Output = Self;
    #[inline]
    #[allow(clippy::suspicious_arithmetic_impl)] // the product rule
    fn mul(self, o: Self) -> Self {
        Dual {
            v: self.v * o.v,
            d: std::array::from_fn(|i| self.d[i] * o.v + self.v * o.d[i]),
        }
    }
}
impl<const N: usize> Div for Dual<N> {
    type Output = Self;
    #[inline]
    #[allow(clippy::suspicious_arithmetic_impl)] // the quotient rule
    fn div(self, o: Self) -> Self {
        let v = self.v / o.v;
        let inv = 1.0 / o.v;
        Dual {
            v,
            d: std::array::from_fn(|i| (self.d[i] - v * o.d[i]) * inv),
        }
    }
}
impl<const N: usize> Neg for Dual<N> {
    type Output = Self;
    #[inline]
    fn neg(self) -> Self {
        Dual {
            v: -self.v,
            d: self.d.map(|x| -x),
        }
    }
}
impl<const N: usize> Add<f64> for Dual<N> {
    type Output = Self;
    #[inline]
    fn add(self, o: f64) -> Self {
        Dual {
            v: self.v + o,
            d: self.d,
        }
    }
}
impl<const N: usize> Sub<f64> for Dual<N> {
    type Output = Self;
    #[inline]
    fn sub(self, o: f64) -> Self {
        Dual {
            v: self.v - o,
            d: self.d,
        }
    }
}
impl<const N: usize> Mul<f64> for Dual<N> {
    type Output = Self;
    #[inline]
    fn mul(self, o: f64) -> Self {
        self.scale(self.v * o, o)
    }
}
impl<const N: usize> Div<f64> for Dual<N> {
    type Output = Self;
    #[inline]
    fn div(self, o: f64) -> Self {
        self.scale(self.v / o, 1.0 / o)
    }
}

impl<const N: usize> Scalar for Dual<N> {
    const TANGENT: bool = true;
    #[inline]
    fn cst(v: f64) -> Self {
        Dual { v, d: [0.0; N] }
    }
    #[inline]
    fn lane(v: f64, l: usize) -> Self {
        Dual::var(v, l)
    }
    #[inline]
    fn re(self) -> f64 {
        self.v
    }
    #[inline]
    fn with_re(self, v: f64) -> Self {
        Dual { v, d: self.d }
    }
    #[inline]
    fn chain(self, f: f64, df: f64) -> Self {
        self.scale(f, df)
    }
    fn chain_n(f: f64, grad: &[f64], keys: &[Self]) -> Self {
        let mut d = [0.0; N];
        for (g, k) in grad.iter().zip(keys) {
            if *g != 0.0 {
                for (a, b) in d.iter_mut().zip(k.d.iter()) {
                    *a += g * b;
                }
            }
        }
        Dual { v: f, d }
    }
    fn sin(self) -> Self {
        let (s, c) = self.v.sin_cos();
        self.scale(s, c)
    }
    fn cos(self) -> Self {
        let (s, c) = self.v.sin_cos();
        self.scale(c, -s)
    }
    fn tan(self) -> Self {
        let t = self.v.tan();
        self.scale(t, 1.0 + t * t)
    }
    fn asin(self) -> Self {
        self.scale(self.v.asin(), 1.0 / (1.0 - self.v * self.v).sqrt())
    }
    fn acos(self) -> Self {
        self.scale(self.v.acos(), -1.0 / (1.0 - self.v * self.v).sqrt())
    }
    fn atan(self) -> Self {
        self.scale(self.v.atan(), 1.0 / (1.0 + self.v * self.v))
    }
    fn atan2(self, x: Self) -> Self {
        let (y, xv) = (self.v, x.v);
        let r2 = y * y + xv * xv;
        let (ky, kx) = if r2 > 0.0 {
            (xv / r2, -y / r2)
        } else {
            (0.0, 0.0)
        };
        Dual {
            v: y.atan2(xv),
            d: std::array::from_fn(|i| ky * self.d[i] + kx * x.d[i]),
        }
    }
    fn exp(self) -> Self {
        let e = self.v.exp();
        self.scale(e, e)
    }
    fn ln(self) -> Self {
        self.scale(self.v.ln(), 1.0 / self.v)
    }
    fn log10(self) -> Self {
        self.scale(self.v.log10(), 1.0 / (self.v * std::f64::consts::LN_10))
    }
    fn log2(self) -> Self {
        self.scale(self.v.log2(), 1.0 / (self.v * std::f64::consts::LN_2))
    }
    fn sqrt(self) -> Self {
        let s = self.v.sqrt();
        // d√x = dx / 2√x; at 0 the derivative is infinite: take 0 for a zero tangent
        let k = if s > 0.0 { 0.5 / s } else { 0.0 };
        self.scale(s, k)
    }
    #[allow(clippy::float_cmp)] // a zero exponent has no x-derivative
    fn powf(self, y: Self) -> Self {
        let v = self.v.powf(y.v);
        let kx = if y.v == 0.0 {
            0.0
        } else {
            y.v * self.v.powf(y.v - 1.0)
        };
        let ky = if self.v > 0.0 { v * self.v.ln() } else { 0.0 };
        Dual {
            v,
            d: std::array::from_fn(|i| kx * self.d[i] + ky * y.d[i]),
        }
    }
    #[allow(clippy::float_cmp)] // a zero exponent has no x-derivative
    fn powc(self, y: f64) -> Self {
        let k = if y == 0.0 {
            0.0
        } else {
            y * self.v.powf(y - 1.0)
        };
        self.scale(self.v.powf(y), k)
    }
    fn powi(self, n: i32) -> Self {
        let k = if n == 0 {
            0.0
        } else {
            f64::from(n) * self.v.powi(n - 1)
        };
        self.scale(self.v.powi(n), k)
    }
    /// At 0 the mean of the one-sided derivatives, 0.
    fn abs(self) -> Self {
        if self.v > 0.0 {
            self
        } else if self.v < 0.0 {
            -self
        } else {
            self.mark_kink();
            if one_sided() {
                return Dual {
                    v: self.v.abs(),
                    d: self.d.map(f64::abs),
                };
            }
            self.scale(self.v.abs(), 0.0)
        }
    }
    /// On a tie the mean of the two derivatives.
    fn min_s(self, y: Self) -> Self {
        if y.v < self.v {
            y
        } else if y.v > self.v {
            self
        } else {
            (self - y).mark_kink();
            let os = one_sided();
            Dual {
                v: self.v,
                d: std::array::from_fn(|i| {
                    if os {
                        self.d[i].min(y.d[i])
                    } else {
                        0.5 * (self.d[i] + y.d[i])
                    }
                }),
            }
        }
    }
    /// On a tie the mean of the two derivatives.
    fn max_s(self, y: Self) -> Self {
        if y.v > self.v {
            y
        } else if y.v < self.v {
            self
        } else {
            (self - y).mark_kink();
            let os = one_sided();
            Dual {
                v: self.v,
                d: std::array::from_fn(|i| {
                    if os {
                        self.d[i].max(y.d[i])
                    } else {
                        0.5 * (self.d[i] + y.d[i])
                    }
                }),
            }
        }
    }
    /// On a bound the mean of the derivatives of the bound and of `self`.
    #[allow(clippy::float_cmp)] // exactly on a bound is the kink
    fn clamp_s(self, lo: Self, hi: Self) -> Self {
        // on a bound: the mean of the bound's and self's derivatives, or one-sidedly the
        // larger on the lower bound (max(self, lo) there) and the smaller on the upper
        let os = one_sided();
        let on = |b: Self, low: bool| Dual {
            v: b.v,
            d: std::array::from_fn(|i| match (os, low) {
                (false, _) => 0.5 * (self.d[i] + b.d[i]),
                (true, true) => self.d[i].max(b.d[i]),
                (true, false) => self.d[i].min(b.d[i]),
            }),
        };
        if self.v < lo.v {
            lo
        } else if self.v > hi.v {
            hi
        } else if self.v == lo.v {
            (self - lo).mark_kink();
            on(lo, true)
        } else if self.v == hi.v {
            (self - hi).mark_kink();
            on(hi, false)
        } else {
            self
        }
    }
    fn mark_kink(self) {
        if N > LANES {
            note_wide(&self.d);
        }
        let m = self.moving_lanes();
        if m != 0 {
            KINKS.with(|c| c.set(c.get() | m));
            if N >= LANES {
                record_kink_key(&self.d[..LANES]);
            } else {
                // (a Narrow number's lanes are no Tangent's: the keys are not kept)
                KINK_KEYS.with(|c| c.borrow_mut().complete = false);
            }
        }
    }
    fn mark_kink_linear(self) {
        if N == WIDE_LANES && self.d.iter().skip(LANES).any(|&x| x != 0.0) {
            WIDE_KINKS.with(|c| {
                let mut k = c.borrow_mut();
                let mut t = [0.0; WIDE_LANES];
                t.copy_from_slice(&self.d[..WIDE_LANES]);
                if k.contains(&t) {
                    // (met again)
                } else if k.len() < KEPT_KINK_KEYS {
                    k.push(t);
                } else {
                    // past the keys kept: the caller cannot record it, so it falls back
                    WIDE_COUPLED.with(|w| w.set(true));
                }
            });
            return;
        }
        self.mark_kink();
    }
    fn mark_jump(self) {
        self.mark_kink();
        let m = self.moving_lanes();
        if m != 0 {
            JUMPS.with(|c| c.set(c.get() | m));
        }
    }
    fn chain_n_sided(f: f64, left: &[f64], right: &[f64], keys: &[Self]) -> Self {
        if !one_sided() {
            return chain_mean(f, left, right, keys);
        }
        let mut d = [0.0; N];
        for ((l, r), k) in left.iter().zip(right).zip(keys) {
            for (a, b) in d.iter_mut().zip(k.d.iter()) {
                // a lane moving the key up takes the slope above, down the one below
                let g = if *b > 0.0 { r } else { l };
                *a += g * b;
            }
        }
        Dual { v: f, d }
    }
    fn switch_sided(b: Self, c: Self, sel_b: bool, along: Self, pos_b: bool, neg_b: bool) -> Self {
        let (sel, other) = if sel_b { (b, c) } else { (c, b) };
        if N > LANES {
            let diff = b - c;
            note_wide(&diff.d);
        }
        if !one_sided() {
            return sel.mean_tangent(other, along);
        }
        // branches equal in every tangent: the same result whichever each lane takes
        if same_lanes(&b.d, &c.d) {
            along.mark_kink_linear();
        } else {
            along.mark_kink();
        }
        Dual {
            v: sel.v,
            d: std::array::from_fn(|i| {
                let a = along.d[i];
                if a > 0.0 {
                    if pos_b { b.d[i] } else { c.d[i] }
                } else if a < 0.0 {
                    if neg_b { b.d[i] } else { c.d[i] }
                } else {
                    sel.d[i]
                }
            }),
        }
    }
    fn mean_tangent(self, o: Self, along: Self) -> Self {
        // branches equal in every tangent: the mean is either, on every lane
        if same_lanes(&self.d, &o.d) {
            along.mark_kink_linear();
        } else {
            along.mark_kink();
        }
        if N > LANES {
            let diff = self - o;
            note_wide(&diff.d);
        }
        Dual {
            v: self.v,
            d: std::array::from_fn(|i| {
                if along.d[i] != 0.0 {
                    0.5 * (self.d[i] + o.d[i])
                } else {
                    self.d[i]
                }
            }),
        }
    }
    fn fmod(self, y: Self) -> Self {
        let q = (self.v / y.v).trunc();
        Dual {
            v: self.v % y.v,
            d: std::array::from_fn(|i| self.d[i] - q * y.d[i]),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Central differences at h = 1e-6 on functions of order 1 are good to about 1e-9.
    const FD_AGREEMENT: f64 = 1e-8;

    /// The kinked keys' record tells a direction a kinked key moves along from one it
    /// does not: a key u + 2w (lanes 1 and 3) on a clamp's bound moves along u and w but
    /// not along (−2, 0, 1) nor v; an |x| at 0 on lane 2 adds v. Past the kept number of
    /// keys the record is incomplete, and every direction counts as moved along.
    #[test]
    fn kinked_keys_tell_the_directions_they_move_along() {
        let along = |u: f64, v: f64, w: f64| {
            let mut d = [0.0; LANES];
            d[1..4].copy_from_slice(&[u, v, w]);
            d
        };
        take_kinks();
        let mut k = Tangent::var(0.5, 1);
        k.d[3] = 2.0;
        let _ = k.clamp_s(Tangent::cst(0.5), Tangent::cst(1.0));
        let keys = take_kink_keys();
        assert!(keys.moves_along(&along(1.0, 0.0, 0.0)));
        assert!(keys.moves_along(&along(0.0, 0.0, 1.0)));
        assert!(!keys.moves_along(&along(-2.0, 0.0, 1.0)));
        assert!(!keys.moves_along(&along(0.0, 1.0, 0.0)));
        let _ = k.clamp_s(Tangent::cst(0.5), Tangent::cst(1.0));
        let _ = Tangent::var(0.0, 2).abs();
        let keys = take_kink_keys();
        assert!(keys.moves_along(&along(0.0, 1.0, 0.0)));
        assert!(!keys.moves_along(&along(-2.0, 0.0, 1.0)));
        for i in 0..=KEPT_KINK_KEYS {
            let mut t = Tangent::var(0.0, 1);
            t.d[1] = 1.0 + i as f64;
            let _ = t.abs();
        }
        assert!(take_kink_keys().moves_along(&along(0.0, 1.0, 0.0)));
        // take_kinks resets the record with the mask
        take_kinks();
        let _ = Tangent::var(0.0, 2).abs();
        assert_eq!(take_kinks(), 1 << 2);
        assert!(!take_kink_keys().moves_along(&along(0.0, 1.0, 0.0)));
    }

    fn check(f: impl Fn(Dual<2>, Dual<2>) -> Dual<2>, g: impl Fn(f64, f64) -> f64, x: f64, y: f64) {
        let r = f(Dual::var(x, 0), Dual::var(y, 1));
        assert_eq!(
            r.v.to_bits(),
            g(x, y).to_bits(),
            "value must be the f64 value"
        );
        let h = 1e-6;
        let dx = (g(x + h, y) - g(x - h, y)) / (2.0 * h);
        let dy = (g(x, y + h) - g(x, y - h)) / (2.0 * h);
        assert!((r.d[0] - dx).abs() < FD_AGREEMENT, "{} vs {dx}", r.d[0]);
        assert!((r.d[1] - dy).abs() < FD_AGREEMENT, "{} vs {dy}", r.d[1]);
    }

    #[test]
    fn derivatives_match_central_differences() {
        check(|x, y| x * y + x / y - y, |x, y| x * y + x / y - y, 0.7, 1.3);
        check(|x, y| x.sin() * y.cos(), |x, y| x.sin() * y.cos(), 0.7, 1.3);
        check(|x, y| x.atan2(y), f64::atan2, 0.7, -1.3);
        check(|x, y| x.powf(y), f64::powf, 0.7, 1.3);
        check(
            |x, y| (x * y).sqrt().exp(),
            |x, y| (x * y).sqrt().exp(),
            0.7,
            1.3,
        );
        check(|x, y| x.asin() + y.ln(), |x, y| x.asin() + y.ln(), 0.3, 1.3);
        check(
            |x, y| x.tan() + y.powi(3),
            |x, y| x.tan() + y.powi(3),
            0.3,
            1.3,
        );
        check(|x, y| x.fmod(y), |x, y| x % y, 2.7, 1.3);
        check(|x, y| x.max_s(y).abs(), |x, y| x.max(y).abs(), -0.7, -1.3);
    }

    /// max(|x|, x) is |x|: central differences at 0 give 0, its one-sided slopes are +1
    /// along +e and +1 along −e (f′(0; −e) = 1), so (1 − 1)/2 = 0. The mean rule, kink by
    /// kink, gives 1/2 (|x| at 0 gets 0, then the tie of 0 and 1 gets 1/2): what
    /// `OneSided` is for. clamp(x, 0, 1) at 0 has slopes 1 above and 0 below.
    #[test]
    #[allow(clippy::float_cmp)] // exact: the slopes are small binary fractions
    fn one_sided_lanes_take_the_branch_their_direction_moves_into() {
        let x = Dual {
            v: 0.0,
            d: [1.0, -1.0],
        };
        let f = |x: Dual<2>| x.abs().max_s(x);
        assert_eq!(f(x).d, [0.5, -0.5]);
        let clamp = |x: Dual<2>| x.clamp_s(Dual::cst(0.0), Dual::cst(1.0));
        assert_eq!(clamp(x).d, [0.5, -0.5]);
        {
            let _on = OneSided::on();
            let up_down = f(x).d;
            assert_eq!(up_down, [1.0, 1.0]);
            assert_eq!(0.5 * (up_down[0] - up_down[1]), 0.0);
            let c = clamp(x).d;
            assert_eq!(c, [1.0, 0.0]);
            assert_eq!(0.5 * (c[0] - c[1]), 0.5);
        }
        // off again once dropped
        assert_eq!(f(x).d, [0.5, -0.5]);
    }

    /// On [`Wide`] numbers a kink whose key moves along a lane past the [`Tangent`] ones
    /// (|a| at 0 with a on lane 16, a clamp's bound, a tie of min and max), or a
    /// continuous switch between branches that differ along one, is told apart
    /// ([`take_wide_coupled`]); a kink on the [`Tangent`] lanes alone is not, and is
    /// recorded on them as on a [`Tangent`]; off a kink nothing is told.
    #[test]
    fn wide_kinks_that_move_along_the_further_lanes_are_told_apart() {
        let on = |l: usize| Wide::var(0.0, l);
        take_kinks();
        take_wide_coupled();
        let _ = on(LANES).abs();
        assert!(take_wide_coupled(), "|a| at 0, a on lane {LANES}");
        let _ = on(2).abs();
        assert!(!take_wide_coupled(), "|v| at 0, v on lane 2");
        assert_eq!(take_kinks(), 1 << 2, "the Tangent lane recorded");
        let _ = (on(2) + on(LANES + 1)).clamp_s(Wide::cst(0.0), Wide::cst(1.0));
        assert!(take_wide_coupled(), "on a clamp's bound");
        let _ = on(LANES).min_s(Wide::cst(0.0));
        assert!(take_wide_coupled(), "a tie of min");
        let _ = on(LANES).max_s(Wide::cst(0.0));
        assert!(take_wide_coupled(), "a tie of max");
        let (b, c) = (on(LANES + 2), Wide::cst(0.0));
        let _ = Wide::switch_sided(b, c, true, on(3), true, false);
        assert!(
            take_wide_coupled(),
            "a switch whose branches differ on lane {}",
            LANES + 2
        );
        let _ = Wide::switch_sided(on(5), c, true, on(3), true, false);
        assert!(
            !take_wide_coupled(),
            "a switch whose branches differ on Tangent lanes"
        );
        let _ = Wide::var(1.0, LANES).abs();
        assert!(!take_wide_coupled(), "|a| off its kink");
        take_kinks();
        // a switch between branches equal in every tangent, its key moving along a
        // further lane: the same result on either branch, so no coupling; its key is kept
        // whole for the caller, not recorded on the Tangent lanes
        drain_wide_kinks(|_| {});
        let key = on(6) * 2.0 + on(LANES) * 0.5;
        let same = on(4) + on(LANES + 1);
        let out = Wide::switch_sided(same, same, true, key, true, false);
        assert_eq!(out, same, "either branch");
        let _ = same.mean_tangent(same, key);
        let one_sided = {
            let _g = OneSided::on();
            Wide::switch_sided(same, same, false, key, true, false)
        };
        assert_eq!(one_sided, same, "either branch, one-sidedly");
        assert!(!take_wide_coupled(), "a switch between equal branches");
        assert_eq!(take_kinks(), 0, "nothing recorded on the Tangent lanes");
        let mut kept = Vec::new();
        drain_wide_kinks(|k| kept.push(*k));
        assert_eq!(kept.len(), 1, "one key (the same key met three times)");
        assert_eq!((kept[0][6], kept[0][LANES]), (2.0, 0.5), "the key whole");
        // the caller records it with the further lane's share: lane 6 and, through the
        // further lane's dependence on lane 1, lane 1
        let mut t = [0.0; LANES];
        t[6] = kept[0][6];
        t[1] = kept[0][LANES] * 3.0;
        record_kink_tangent(&t);
        assert_eq!(take_kinks(), (1 << 6) | (1 << 1), "the total key's lanes");
        // branches that differ: a coupling as before
        let _ = Wide::switch_sided(same, on(4), true, key, true, false);
        assert!(
            take_wide_coupled(),
            "a switch whose branches differ, key on lane {LANES}"
        );
        drain_wide_kinks(|_| {});
        take_kinks();
    }
}
