//! Property registry, expression trees and their compiled flat form: a stack
//! machine over the workspace's value array. Every property is resolved to an
//! index at load; evaluation does no string look-up and no allocation.

use super::table::Table;
use crate::dual::Scalar;
use std::collections::HashMap;

/// Normalise a JSBSim property name: drop a leading `/`, `[0]` indices and
/// surrounding blanks (SGPropertyNode treats `a[0]/b` as `a/b`).
pub fn normalize(name: &str) -> String {
    let n = name.trim();
    let n = n.strip_prefix('/').unwrap_or(n);
    n.replace("[0]", "")
}

/// Edit distance between two strings (for "did you mean" hints).
pub fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut prev: Vec<usize> = (0..=b.len()).collect();
    let mut cur = vec![0; b.len() + 1];
    for (i, ca) in a.chars().enumerate() {
        cur[0] = i + 1;
        for (j, cb) in b.iter().enumerate() {
            let sub = prev[j] + usize::from(ca != *cb);
            cur[j + 1] = sub.min(prev[j + 1] + 1).min(cur[j] + 1);
        }
        std::mem::swap(&mut prev, &mut cur);
    }
    prev[b.len()]
}

/// Name ↔ index map of all properties of a model.
#[derive(Debug, Clone, Default)]
pub struct Registry {
    /// Names by index.
    pub names: Vec<String>,
    map: HashMap<String, usize>,
}

impl Registry {
    /// Index of a (normalised) name, adding it if new.
    pub fn intern(&mut self, name: &str) -> usize {
        let n = normalize(name);
        if let Some(&i) = self.map.get(&n) {
            return i;
        }
        let i = self.names.len();
        self.names.push(n.clone());
        self.map.insert(n, i);
        i
    }
    /// Index of a name if known.
    pub fn get(&self, name: &str) -> Option<usize> {
        self.map.get(&normalize(name)).copied()
    }
    /// Number of properties.
    pub fn len(&self) -> usize {
        self.names.len()
    }
    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.names.is_empty()
    }
    /// The known name nearest to `name` among `candidates` (indices).
    pub fn nearest<'a>(
        &'a self,
        name: &str,
        candidates: impl Iterator<Item = usize>,
    ) -> Option<&'a str> {
        let n = normalize(name);
        candidates
            .filter_map(|i| {
                self.names
                    .get(i)
                    .map(|s| (edit_distance(&n, s), s.as_str()))
            })
            .filter(|(d, _)| *d <= 4.max(n.len() / 4))
            .min_by_key(|(d, _)| *d)
            .map(|(_, s)| s)
    }
}

/// One-argument operators.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[allow(missing_docs)]
pub enum Un {
    Neg,
    Abs,
    Sin,
    Cos,
    Tan,
    Asin,
    Acos,
    Atan,
    Exp,
    Ln,
    Log10,
    Log2,
    Sqrt,
    Floor,
    Ceil,
    Sign,
    Not,
    Integer,
    Fraction,
    ToRad,
    ToDeg,
    Round,
}

/// Two-argument operators.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[allow(missing_docs)]
pub enum Bin {
    Add,
    Sub,
    Mul,
    Div,
    Pow,
    Atan2,
    Min,
    Max,
    Lt,
    Le,
    Gt,
    Ge,
    Eq,
    Ne,
    And,
    Or,
    Fmod,
    Mod,
    RoundMultiple,
}

/// An expression tree (built at load, compiled to [`Op`]s).
#[derive(Debug, Clone, PartialEq)]
pub enum Expr {
    /// A number.
    Const(f64),
    /// A property value.
    Prop(usize),
    /// A unary operator.
    Un(Un, Box<Expr>),
    /// A binary operator.
    Bin(Bin, Box<Expr>, Box<Expr>),
    /// `if a != 0 { b } else { c }`.
    IfThen(Box<Expr>, Box<Expr>, Box<Expr>),
    /// Table look-up: table index and keys in axis order.
    Table(usize, Vec<Expr>),
    /// JSBSim `<switch>`: index then values.
    Switch(Vec<Expr>),
    /// JSBSim `<interpolate1d>`: x, then (x_i, y_i) pairs.
    Interp1d(Vec<Expr>),
    /// `clamp(x, min, max)`.
    Clamp(Box<Expr>, Box<Expr>, Box<Expr>),
}

impl Expr {
    /// Fold `op` over `args` left to right (`args` non-empty).
    pub fn fold(op: Bin, mut args: Vec<Expr>) -> Expr {
        if args.is_empty() {
            return Expr::Const(0.0);
        }
        let first = args.remove(0);
        args.into_iter()
            .fold(first, |a, b| Expr::Bin(op, Box::new(a), Box::new(b)))
    }
    /// Every property this expression reads.
    pub fn reads(&self, out: &mut Vec<usize>) {
        match self {
            Expr::Const(_) => {}
            Expr::Prop(i) => out.push(*i),
            Expr::Un(_, a) => a.reads(out),
            Expr::Bin(_, a, b) => {
                a.reads(out);
                b.reads(out);
            }
            Expr::IfThen(a, b, c) | Expr::Clamp(a, b, c) => {
                a.reads(out);
                b.reads(out);
                c.reads(out);
            }
            Expr::Table(_, v) | Expr::Switch(v) | Expr::Interp1d(v) => {
                v.iter().for_each(|e| e.reads(out))
            }
        }
    }
    /// Constant value if the expression has no property in it.
    pub fn constant(&self, tables: &[Table]) -> Option<f64> {
        let mut r = Vec::new();
        self.reads(&mut r);
        if !r.is_empty() {
            return None;
        }
        let mut ops = Vec::new();
        let mut depth = 0;
        let mut max = 0;
        compile(self, &mut ops, &mut depth, &mut max);
        let mut stack = Vec::with_capacity(max + 1);
        run(&ops, &mut [], &mut stack, tables, max);
        stack.pop()
    }
}

/// A compiled instruction.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Op {
    /// Push a number.
    Const(f64),
    /// Push a property value.
    Load(u32),
    /// Pop into a property.
    Store(u32),
    /// Apply a unary operator to the top.
    Un(Un),
    /// Pop b, pop a, push a op b.
    Bin(Bin),
    /// Pop c, b, a; push a != 0 ? b : c.
    IfThen,
    /// Pop the keys of table i and push its value.
    Table(u32),
    /// Pop n values (index, values...) and push the selected one.
    Switch(u16),
    /// Pop n values (x, x0, y0, ...) and push the interpolated one.
    Interp(u16),
    /// Pop max, min, x; push clamp.
    Clamp,
    /// top = top op value\[i\] (a binary operator whose right side is a property).
    BinLoad(Bin, u32),
    /// top = top op c.
    BinConst(Bin, f64),
    /// top *= value\[i\].
    MulLoad(u32),
    /// top *= c.
    MulConst(f64),
    /// top += value\[i\].
    AddLoad(u32),
    /// push value\[a\] · value\[b\].
    LoadMul(u32, u32),
    /// push table t at key value\[i\] (1-D).
    Table1P(u32, u32),
    /// push table t at keys value\[i\], value\[j\] (2-D).
    Table2P(u32, u32, u32),
    /// Pop b, pop a, push a + b.
    Add,
    /// Pop b, pop a, push a − b.
    Sub,
    /// Pop c, b, y, x; push (x cmp y) ? b : c, for an `ifthen` on a comparison (on
    /// dual numbers a tie x = y between branches of equal value is a kink: the mean of
    /// the branches' derivatives).
    IfCmp(Bin),
    /// Pop b, pop a, push a · b.
    Mul,
    /// top += c.
    AddConst(f64),
    /// top −= value\[i\].
    SubLoad(u32),
}

/// Emit ops for `e`, tracking the stack depth.
pub fn compile(e: &Expr, ops: &mut Vec<Op>, depth: &mut usize, max: &mut usize) {
    let mut push = |ops: &mut Vec<Op>, op: Op, depth: &mut usize, delta_in: usize| {
        ops.push(op);
        *depth = *depth + 1 - delta_in;
        *max = (*max).max(*depth);
    };
    match e {
        Expr::Const(v) => push(ops, Op::Const(*v), depth, 0),
        Expr::Prop(i) => push(ops, Op::Load(*i as u32), depth, 0),
        Expr::Un(u, a) => {
            compile(a, ops, depth, max);
            ops.push(Op::Un(*u));
        }
        Expr::Bin(Bin::Mul, x, y) if matches!((&**x, &**y), (Expr::Prop(_), Expr::Prop(_))) => {
            if let (Expr::Prop(a), Expr::Prop(c)) = (&**x, &**y) {
                push(ops, Op::LoadMul(*a as u32, *c as u32), depth, 0);
            }
        }
        Expr::Table(t, keys)
            if keys.len() <= 2 && keys.iter().all(|k| matches!(k, Expr::Prop(_))) =>
        {
            let ix: Vec<u32> = keys
                .iter()
                .map(|k| if let Expr::Prop(i) = k { *i as u32 } else { 0 })
                .collect();
            let op = if ix.len() == 1 {
                Op::Table1P(*t as u32, ix[0])
            } else {
                Op::Table2P(*t as u32, ix[0], ix[1])
            };
            push(ops, op, depth, 0);
        }
        Expr::Bin(b, x, y) => {
            compile(x, ops, depth, max);
            match (b, &**y) {
                (Bin::Mul, Expr::Prop(i)) => ops.push(Op::MulLoad(*i as u32)),
                (Bin::Add, Expr::Prop(i)) => ops.push(Op::AddLoad(*i as u32)),
                (Bin::Mul, Expr::Const(c)) => ops.push(Op::MulConst(*c)),
                (Bin::Add, Expr::Const(c)) => ops.push(Op::AddConst(*c)),
                (Bin::Sub, Expr::Prop(i)) => ops.push(Op::SubLoad(*i as u32)),
                (_, Expr::Prop(i)) => ops.push(Op::BinLoad(*b, *i as u32)),
                (_, Expr::Const(c)) => ops.push(Op::BinConst(*b, *c)),
                _ => {
                    compile(y, ops, depth, max);
                    ops.push(match b {
                        Bin::Add => Op::Add,
                        Bin::Sub => Op::Sub,
                        Bin::Mul => Op::Mul,
                        _ => Op::Bin(*b),
                    });
                    *depth -= 1;
                }
            }
        }
        Expr::IfThen(a, b, c)
            if matches!(&**a, Expr::Bin(Bin::Lt | Bin::Le | Bin::Gt | Bin::Ge, _, _)) =>
        {
            if let Expr::Bin(cmp, x, y) = &**a {
                compile(x, ops, depth, max);
                compile(y, ops, depth, max);
                compile(b, ops, depth, max);
                compile(c, ops, depth, max);
                ops.push(Op::IfCmp(*cmp));
                *depth -= 3;
            }
        }
        Expr::IfThen(a, b, c) | Expr::Clamp(a, b, c) => {
            compile(a, ops, depth, max);
            compile(b, ops, depth, max);
            compile(c, ops, depth, max);
            ops.push(if matches!(e, Expr::IfThen(..)) {
                Op::IfThen
            } else {
                Op::Clamp
            });
            *depth -= 2;
        }
        Expr::Table(t, keys) => {
            for k in keys {
                compile(k, ops, depth, max);
            }
            ops.push(Op::Table(*t as u32));
            *depth = *depth + 1 - keys.len();
        }
        Expr::Switch(v) | Expr::Interp1d(v) => {
            for k in v {
                compile(k, ops, depth, max);
            }
            let n = v.len().min(u16::MAX as usize) as u16;
            ops.push(if matches!(e, Expr::Switch(_)) {
                Op::Switch(n)
            } else {
                Op::Interp(n)
            });
            *depth = *depth + 1 - v.len();
        }
    }
}

#[inline]
fn un<S: Scalar>(u: Un, x: S) -> S {
    let r = x.re();
    match u {
        Un::Neg => -x,
        Un::Abs => x.abs(),
        Un::Sin => x.sin(),
        Un::Cos => x.cos(),
        Un::Tan => x.tan(),
        Un::Asin => x.asin(),
        Un::Acos => x.acos(),
        Un::Atan => x.atan(),
        Un::Exp => x.exp(),
        Un::Ln => {
            if r > 0.0 {
                x.ln()
            } else {
                S::cst(-f64::MAX)
            }
        }
        Un::Log10 => {
            if r > 0.0 {
                x.log10()
            } else {
                S::cst(-f64::MAX)
            }
        }
        Un::Log2 => {
            if r > 0.0 {
                x.log2()
            } else {
                S::cst(-f64::MAX)
            }
        }
        Un::Sqrt => {
            if r >= 0.0 {
                x.sqrt()
            } else {
                S::cst(-f64::MAX)
            }
        }
        Un::Floor => S::cst(r.floor()),
        Un::Ceil => S::cst(r.ceil()),
        Un::Sign => {
            if r == 0.0 {
                // a jump on the point
                x.mark_jump();
            }
            S::cst(if r < 0.0 { -1.0 } else { 1.0 })
        }
        Un::Not => S::cst(if r != 0.0 { 0.0 } else { 1.0 }),
        Un::Integer => S::cst(r.trunc()),
        // derivative 1 between the integers
        Un::Fraction => x.with_re(r.fract()),
        Un::ToRad => x * std::f64::consts::PI / 180.0,
        Un::ToDeg => x * 180.0 / std::f64::consts::PI,
        Un::Round => S::cst(r.round()),
    }
}

#[inline]
fn b2f<S: Scalar>(b: bool) -> S {
    S::cst(if b { 1.0 } else { 0.0 })
}

#[inline]
#[allow(clippy::float_cmp)] // JSBSim's eq/nq and quotient compare exactly
fn bin<S: Scalar>(b: Bin, x: S, y: S) -> S {
    let (xr, yr) = (x.re(), y.re());
    match b {
        Bin::Add => x + y,
        Bin::Sub => x - y,
        Bin::Mul => x * y,
        // JSBSim's <quotient> returns HUGE_VAL on a zero divisor
        Bin::Div => {
            if yr != 0.0 {
                x / y
            } else {
                S::cst(f64::MAX)
            }
        }
        Bin::Pow => x.powf(y),
        Bin::Atan2 => x.atan2(y),
        Bin::Min => x.min_s(y),
        Bin::Max => x.max_s(y),
        Bin::Lt => b2f(xr < yr),
        Bin::Le => b2f(xr <= yr),
        Bin::Gt => b2f(xr > yr),
        Bin::Ge => b2f(xr >= yr),
        Bin::Eq => b2f(xr == yr),
        Bin::Ne => b2f(xr != yr),
        Bin::And => b2f(xr != 0.0 && yr != 0.0),
        Bin::Or => b2f(xr != 0.0 || yr != 0.0),
        Bin::Fmod => {
            if yr != 0.0 {
                x.fmod(y)
            } else {
                S::cst(f64::MAX)
            }
        }
        Bin::Mod => {
            let (a, c) = (xr as i64, yr as i64);
            S::cst(if c != 0 { (a % c) as f64 } else { 0.0 })
        }
        Bin::RoundMultiple => {
            if yr != 0.0 {
                y * (xr / yr).round()
            } else {
                x
            }
        }
    }
}

/// Depth of the fixed stack of [`run`]; deeper programs use a heap stack.
pub const FAST_STACK: usize = 64;

/// Depth of the smaller fixed stack [`run`] takes for programs shallower than it (most).
const SHALLOW_STACK: usize = 16;

/// Run compiled ops over `values`. `stack` is scratch for programs deeper than
/// [`FAST_STACK`] (its capacity must be the program's maximum depth for the
/// run to be allocation-free); `max_depth` is the program's depth. Generic over the
/// scalar: `f64` for values, [`crate::dual::Dual`] for values with derivatives.
#[inline]
pub fn run<S: Scalar>(
    ops: &[Op],
    values: &mut [S],
    stack: &mut Vec<S>,
    tables: &[Table],
    max_depth: usize,
) {
    // the smaller stack where it serves: the array is cleared on every run, and for a
    // dual number with 16 lanes the full one is 8.7 kB
    if max_depth < SHALLOW_STACK {
        run_fast::<S, SHALLOW_STACK>(ops, values, tables);
    } else if max_depth < FAST_STACK {
        run_fast::<S, FAST_STACK>(ops, values, tables);
    } else {
        run_vec(ops, values, stack, tables);
    }
}

#[inline]
fn load<S: Scalar>(values: &[S], i: u32) -> S {
    values.get(i as usize).copied().unwrap_or_default()
}

/// `(x cmp y) ? b : c`; on dual numbers a tie x = y between branches of equal value
/// (a continuous switch, on its kink) gets the mean of the branches' derivatives along
/// the lanes that move x − y (the others keep the selected branch's).
#[inline]
#[allow(clippy::float_cmp)] // a tie is exact equality
fn if_cmp<S: Scalar>(cmp: Bin, x: S, y: S, b: S, c: S) -> S {
    let v = if bin(cmp, x, y).re() != 0.0 { b } else { c };
    if S::TANGENT && x.re() == y.re() {
        if b.re() == c.re() {
            // which branch each side of the tie takes
            let sel_b = bin(cmp, x, y).re() != 0.0;
            let pos_b = bin(cmp, S::cst(1.0), S::cst(0.0)).re() != 0.0;
            let neg_b = bin(cmp, S::cst(0.0), S::cst(1.0)).re() != 0.0;
            S::switch_sided(b, c, sel_b, x - y, pos_b, neg_b)
        } else {
            // a jump on the point
            (x - y).mark_jump();
            v
        }
    } else {
        v
    }
}

#[inline]
fn clamp_or_keep<S: Scalar>(a: S, b: S, c: S) -> S {
    if b.re() <= c.re() { a.clamp_s(b, c) } else { a }
}

/// The interpreter with a fixed stack on the machine stack. Indices are
/// masked, so even a malformed program cannot panic (it computes garbage).
/// `D` (a power of two) is the stack's depth.
fn run_fast<S: Scalar, const D: usize>(ops: &[Op], values: &mut [S], tables: &[Table]) {
    let mask: usize = D - 1;
    let mut st = [S::default(); D];
    let mut sp: usize = 0;
    let mut keys = [S::default(); 8];
    for op in ops {
        match *op {
            Op::Const(v) => {
                st[sp & mask] = S::cst(v);
                sp = sp.wrapping_add(1);
            }
            Op::Load(i) => {
                st[sp & mask] = load(values, i);
                sp = sp.wrapping_add(1);
            }
            Op::Store(i) => {
                sp = sp.wrapping_sub(1);
                if let Some(s) = values.get_mut(i as usize) {
                    *s = st[sp & mask];
                }
            }
            Op::LoadMul(a, b) => {
                st[sp & mask] = load(values, a) * load(values, b);
                sp = sp.wrapping_add(1);
            }
            Op::Table1P(t, i) => {
                st[sp & mask] = tables
                    .get(t as usize)
                    .map(|tb| tb.lookup_s(&[load(values, i)]))
                    .unwrap_or_default();
                sp = sp.wrapping_add(1);
            }
            Op::Table2P(t, i, j) => {
                st[sp & mask] = tables
                    .get(t as usize)
                    .map(|tb| tb.lookup_s(&[load(values, i), load(values, j)]))
                    .unwrap_or_default();
                sp = sp.wrapping_add(1);
            }
            Op::Add | Op::Sub | Op::Mul => {
                sp = sp.wrapping_sub(1);
                let y = st[sp & mask];
                let t = &mut st[sp.wrapping_sub(1) & mask];
                match op {
                    Op::Add => *t = *t + y,
                    Op::Sub => *t = *t - y,
                    _ => *t = *t * y,
                }
            }
            Op::AddConst(c) => {
                let t = &mut st[sp.wrapping_sub(1) & mask];
                *t = *t + c;
            }
            Op::SubLoad(i) => {
                let t = &mut st[sp.wrapping_sub(1) & mask];
                *t = *t - load(values, i);
            }
            Op::MulLoad(i) => {
                let t = &mut st[sp.wrapping_sub(1) & mask];
                *t = *t * load(values, i);
            }
            Op::AddLoad(i) => {
                let t = &mut st[sp.wrapping_sub(1) & mask];
                *t = *t + load(values, i);
            }
            Op::MulConst(c) => {
                let t = &mut st[sp.wrapping_sub(1) & mask];
                *t = *t * c;
            }
            Op::BinLoad(b, i) => {
                let t = &mut st[sp.wrapping_sub(1) & mask];
                *t = bin(b, *t, load(values, i));
            }
            Op::BinConst(b, c) => {
                let t = &mut st[sp.wrapping_sub(1) & mask];
                *t = bin(b, *t, S::cst(c));
            }
            Op::Un(u) => {
                let t = &mut st[sp.wrapping_sub(1) & mask];
                *t = un(u, *t);
            }
            Op::Bin(b) => {
                sp = sp.wrapping_sub(1);
                let y = st[sp & mask];
                let t = &mut st[sp.wrapping_sub(1) & mask];
                *t = bin(b, *t, y);
            }
            Op::IfCmp(cmp) => {
                let c = st[sp.wrapping_sub(1) & mask];
                let b = st[sp.wrapping_sub(2) & mask];
                let y = st[sp.wrapping_sub(3) & mask];
                let x = st[sp.wrapping_sub(4) & mask];
                sp = sp.wrapping_sub(3);
                st[sp.wrapping_sub(1) & mask] = if_cmp(cmp, x, y, b, c);
            }
            Op::IfThen | Op::Clamp => {
                let c = st[sp.wrapping_sub(1) & mask];
                let b = st[sp.wrapping_sub(2) & mask];
                let a = st[sp.wrapping_sub(3) & mask];
                sp = sp.wrapping_sub(2);
                st[sp.wrapping_sub(1) & mask] = if matches!(op, Op::IfThen) {
                    if a.re() != 0.0 { b } else { c }
                } else {
                    clamp_or_keep(a, b, c)
                };
            }
            Op::Table(t) => {
                let v = match tables.get(t as usize) {
                    Some(tb) => {
                        let n = tb.dims().min(keys.len());
                        for k in (0..n).rev() {
                            sp = sp.wrapping_sub(1);
                            keys[k] = st[sp & mask];
                        }
                        tb.lookup_s(&keys[..n])
                    }
                    None => S::default(),
                };
                st[sp & mask] = v;
                sp = sp.wrapping_add(1);
            }
            Op::Switch(n) | Op::Interp(n) => {
                let n = n as usize;
                let base = sp.wrapping_sub(n);
                let v = match st.get(base..sp) {
                    Some(s) if matches!(op, Op::Switch(_)) => switch(s),
                    Some(s) => interp(s),
                    None => S::default(),
                };
                sp = base;
                st[sp & mask] = v;
                sp = sp.wrapping_add(1);
            }
        }
    }
}

fn switch<S: Scalar>(s: &[S]) -> S {
    let n = s.len();
    let idx = s.first().map(|x| x.re()).unwrap_or(0.0);
    let i = if idx >= 0.0 {
        (idx + 0.5) as usize
    } else {
        usize::MAX
    };
    if i < n.saturating_sub(1) {
        s.get(1 + i).copied().unwrap_or_default()
    } else {
        S::default()
    }
}

fn interp<S: Scalar>(s: &[S]) -> S {
    let x = s.first().copied().unwrap_or_default();
    let m = (s.len().saturating_sub(1)) / 2;
    if m == 0 {
        S::default()
    } else if x.re() <= s[1].re() {
        s[2]
    } else if x.re() >= s[2 * m - 1].re() {
        s[2 * m]
    } else {
        let mut v = s[2 * m];
        for k in 1..m {
            let (x0, y0, x1, y1) = (s[2 * k - 1], s[2 * k], s[2 * k + 1], s[2 * k + 2]);
            if x.re() <= x1.re() {
                v = if x1.re() > x0.re() {
                    y0 + (x - x0) * (y1 - y0) / (x1 - x0)
                } else {
                    y1
                };
                break;
            }
        }
        v
    }
}

/// The interpreter with a heap stack, for deep programs.
fn run_vec<S: Scalar>(ops: &[Op], values: &mut [S], stack: &mut Vec<S>, tables: &[Table]) {
    let mut keys = [S::default(); 8];
    stack.clear();
    for op in ops {
        match *op {
            Op::Const(v) => stack.push(S::cst(v)),
            Op::Load(i) => stack.push(load(values, i)),
            Op::Store(i) => {
                let v = stack.pop().unwrap_or_default();
                if let Some(s) = values.get_mut(i as usize) {
                    *s = v;
                }
            }
            Op::LoadMul(a, b) => stack.push(load(values, a) * load(values, b)),
            Op::Table1P(t, i) => stack.push(
                tables
                    .get(t as usize)
                    .map(|tb| tb.lookup_s(&[load(values, i)]))
                    .unwrap_or_default(),
            ),
            Op::Table2P(t, i, j) => stack.push(
                tables
                    .get(t as usize)
                    .map(|tb| tb.lookup_s(&[load(values, i), load(values, j)]))
                    .unwrap_or_default(),
            ),
            Op::Add | Op::Sub | Op::Mul => {
                let y = stack.pop().unwrap_or_default();
                if let Some(x) = stack.last_mut() {
                    match op {
                        Op::Add => *x = *x + y,
                        Op::Sub => *x = *x - y,
                        _ => *x = *x * y,
                    }
                }
            }
            Op::AddConst(c) => {
                if let Some(x) = stack.last_mut() {
                    *x = *x + c;
                }
            }
            Op::SubLoad(i) => {
                if let Some(x) = stack.last_mut() {
                    *x = *x - load(values, i);
                }
            }
            Op::MulLoad(i) => {
                if let Some(x) = stack.last_mut() {
                    *x = *x * load(values, i);
                }
            }
            Op::AddLoad(i) => {
                if let Some(x) = stack.last_mut() {
                    *x = *x + load(values, i);
                }
            }
            Op::MulConst(c) => {
                if let Some(x) = stack.last_mut() {
                    *x = *x * c;
                }
            }
            Op::BinLoad(b, i) => {
                if let Some(x) = stack.last_mut() {
                    *x = bin(b, *x, load(values, i));
                }
            }
            Op::BinConst(b, c) => {
                if let Some(x) = stack.last_mut() {
                    *x = bin(b, *x, S::cst(c));
                }
            }
            Op::Un(u) => {
                if let Some(x) = stack.last_mut() {
                    *x = un(u, *x);
                }
            }
            Op::Bin(b) => {
                let y = stack.pop().unwrap_or_default();
                if let Some(x) = stack.last_mut() {
                    *x = bin(b, *x, y);
                }
            }
            Op::IfCmp(cmp) => {
                let c = stack.pop().unwrap_or_default();
                let b = stack.pop().unwrap_or_default();
                let y = stack.pop().unwrap_or_default();
                let x = stack.pop().unwrap_or_default();
                stack.push(if_cmp(cmp, x, y, b, c));
            }
            Op::IfThen | Op::Clamp => {
                let c = stack.pop().unwrap_or_default();
                let b = stack.pop().unwrap_or_default();
                let a = stack.pop().unwrap_or_default();
                stack.push(if matches!(op, Op::IfThen) {
                    if a.re() != 0.0 { b } else { c }
                } else {
                    clamp_or_keep(a, b, c)
                });
            }
            Op::Table(t) => {
                let v = match tables.get(t as usize) {
                    Some(tb) => {
                        let n = tb.dims().min(keys.len());
                        for k in (0..n).rev() {
                            keys[k] = stack.pop().unwrap_or_default();
                        }
                        tb.lookup_s(&keys[..n])
                    }
                    None => S::default(),
                };
                stack.push(v);
            }
            Op::Switch(n) | Op::Interp(n) => {
                let base = stack.len().saturating_sub(n as usize);
                let v = if matches!(op, Op::Switch(_)) {
                    switch(&stack[base..])
                } else {
                    interp(&stack[base..])
                };
                stack.truncate(base);
                stack.push(v);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    /// Exact arithmetic on small integers and halves.
    const TOL: f64 = 1e-12;

    fn eval(e: &Expr, values: &mut [f64]) -> f64 {
        let mut ops = Vec::new();
        let (mut d, mut m) = (0, 0);
        compile(e, &mut ops, &mut d, &mut m);
        assert_eq!(d, 1);
        let mut st = Vec::with_capacity(m);
        // both interpreters must agree
        let mut v2 = values.to_vec();
        run_vec(&ops, &mut v2, &mut st, &[]);
        assert_eq!(st.len(), 1);
        let r = st[0];
        let mut v3 = values.to_vec();
        v3.push(0.0);
        let slot = v3.len() - 1;
        ops.push(Op::Store(slot as u32));
        run(&ops, &mut v3, &mut st, &[], m);
        assert_eq!(v3[slot].to_bits(), r.to_bits());
        r
    }

    /// Programs of every stack depth, on either side of the two fixed stacks' sizes
    /// ([`SHALLOW_STACK`], [`FAST_STACK`]) and past them (the heap stack), give the same
    /// as the stack-vector interpreter, to the bit: x·(x·(…·(x + 1)…)) nested n deep,
    /// with x = 1.5, whose operands pile up on the stack before the innermost sum.
    #[test]
    fn every_stack_depth_runs_alike() {
        for n in [1, 14, 15, 16, 17, 40, 62, 63, 64, 65, 90] {
            let mut e = Expr::Bin(
                Bin::Add,
                Box::new(Expr::Prop(0)),
                Box::new(Expr::Const(1.0)),
            );
            for _ in 0..n {
                e = Expr::Bin(Bin::Mul, Box::new(Expr::Prop(0)), Box::new(e));
            }
            let (mut d, mut depth) = (0, 0);
            compile(&e, &mut Vec::new(), &mut d, &mut depth);
            assert!(depth > n as usize, "depth {depth} for {n} nested products");
            let mut v = [1.5];
            let want = 2.5 * 1.5f64.powi(n);
            let got = eval(&e, &mut v);
            assert!(
                (got - want).abs() <= TOL * want,
                "depth {n}: {got} vs {want}"
            );
        }
    }

    #[test]
    fn arithmetic_and_logic() {
        let mut v = [2.0, 3.0];
        // (2*3 + 1) / 2 = 3.5
        let e = Expr::Bin(
            Bin::Div,
            Box::new(Expr::Bin(
                Bin::Add,
                Box::new(Expr::fold(Bin::Mul, vec![Expr::Prop(0), Expr::Prop(1)])),
                Box::new(Expr::Const(1.0)),
            )),
            Box::new(Expr::Const(2.0)),
        );
        assert!((eval(&e, &mut v) - 3.5).abs() < TOL);
        let e = Expr::IfThen(
            Box::new(Expr::Bin(
                Bin::Gt,
                Box::new(Expr::Prop(0)),
                Box::new(Expr::Prop(1)),
            )),
            Box::new(Expr::Const(7.0)),
            Box::new(Expr::Const(9.0)),
        );
        assert!((eval(&e, &mut v) - 9.0).abs() < TOL);
        // quotient by zero gives a huge value, as JSBSim's HUGE_VAL
        let e = Expr::Bin(
            Bin::Div,
            Box::new(Expr::Const(1.0)),
            Box::new(Expr::Const(0.0)),
        );
        assert!(eval(&e, &mut v) > 1e300);
        // interpolate1d: x=1.5 between (1, 10) and (2, 20) -> 15
        let e = Expr::Interp1d(vec![
            Expr::Const(1.5),
            Expr::Const(1.0),
            Expr::Const(10.0),
            Expr::Const(2.0),
            Expr::Const(20.0),
        ]);
        assert!((eval(&e, &mut v) - 15.0).abs() < TOL);
        let e = Expr::Switch(vec![Expr::Const(1.0), Expr::Const(4.0), Expr::Const(5.0)]);
        assert!((eval(&e, &mut v) - 5.0).abs() < TOL);
    }

    #[test]
    fn names_and_hints() {
        assert_eq!(
            normalize("/fcs/throttle-cmd-norm[0]"),
            "fcs/throttle-cmd-norm"
        );
        assert_eq!(edit_distance("aero/qbar-pfs", "aero/qbar-psf"), 2);
        let mut r = Registry::default();
        r.intern("aero/qbar-psf");
        r.intern("aero/alpha-rad");
        assert_eq!(
            r.nearest("aero/qbar-pfs", 0..r.len()),
            Some("aero/qbar-psf")
        );
    }
}
