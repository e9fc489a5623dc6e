//! Exact symbolic algebra: rationals and Laurent polynomials in the parameters.
//!
//! Matrix entries are kept as polynomials whose coefficients are exact
//! rationals, so like terms collect exactly (`ks - ks` is zero, not `1e-17`)
//! and symmetry of `M`, `C`, `K` holds by construction. Nothing here is ever
//! evaluated in floating point at expansion time.

use std::collections::BTreeMap;
use std::fmt;

/// Arithmetic overflowed the exact `i128` representation.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Overflow;

/// The message for arithmetic that left the exact `i128` rationals.
pub const OVERFLOW: &str = "numbers too large for exact arithmetic";

/// A reduced fraction `num / den` with `den > 0`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct Rational {
    num: i128,
    den: i128,
}

fn gcd(mut a: i128, mut b: i128) -> i128 {
    a = a.abs();
    b = b.abs();
    while b != 0 {
        let t = a % b;
        a = b;
        b = t;
    }
    a
}

impl Rational {
    pub const ZERO: Rational = Rational { num: 0, den: 1 };
    pub const ONE: Rational = Rational { num: 1, den: 1 };

    /// `num / den`, reduced; `None` when `den` is zero or either part is
    /// `i128::MIN`, whose magnitude does not fit: keeping it out makes
    /// `neg`, `abs` and the sign normalisation below total.
    pub fn new(num: i128, den: i128) -> Option<Rational> {
        if den == 0 || num == i128::MIN || den == i128::MIN {
            return None;
        }
        let g = gcd(num, den).max(1);
        let sign = if den < 0 { -1 } else { 1 };
        Some(Rational {
            num: sign * num / g,
            den: sign * den / g,
        })
    }

    /// The integer `n` (a loop variable's value: always far inside `i128`).
    pub fn integer(n: i64) -> Rational {
        Rational {
            num: i128::from(n),
            den: 1,
        }
    }

    pub fn num(self) -> i128 {
        self.num
    }

    pub fn den(self) -> i128 {
        self.den
    }

    pub fn is_zero(self) -> bool {
        self.num == 0
    }

    /// The nearest `f64` of each part, divided (for evaluation, not for code).
    pub fn to_f64(self) -> f64 {
        self.num as f64 / self.den as f64
    }

    pub fn is_negative(self) -> bool {
        self.num < 0
    }

    pub fn abs(self) -> Rational {
        Rational {
            num: self.num.abs(),
            den: self.den,
        }
    }

    pub fn neg(self) -> Rational {
        Rational {
            num: -self.num,
            den: self.den,
        }
    }

    pub fn add(self, o: Rational) -> Result<Rational, Overflow> {
        let num = self
            .num
            .checked_mul(o.den)
            .and_then(|a| o.num.checked_mul(self.den).and_then(|b| a.checked_add(b)))
            .ok_or(Overflow)?;
        let den = self.den.checked_mul(o.den).ok_or(Overflow)?;
        Rational::new(num, den).ok_or(Overflow)
    }

    pub fn mul(self, o: Rational) -> Result<Rational, Overflow> {
        let num = self.num.checked_mul(o.num).ok_or(Overflow)?;
        let den = self.den.checked_mul(o.den).ok_or(Overflow)?;
        Rational::new(num, den).ok_or(Overflow)
    }

    /// `self / o`; `None` inside the `Ok` when `o` is zero.
    pub fn div(self, o: Rational) -> Result<Option<Rational>, Overflow> {
        if o.is_zero() {
            return Ok(None);
        }
        let num = self.num.checked_mul(o.den).ok_or(Overflow)?;
        let den = self.den.checked_mul(o.num).ok_or(Overflow)?;
        Rational::new(num, den).ok_or(Overflow).map(Some)
    }

    /// Parses a Rust numeric literal's digits (`49_340.0`, `2.5e-3`, `7`) exactly.
    pub fn parse_decimal(text: &str) -> Option<Rational> {
        let text: String = text.chars().filter(|c| *c != '_').collect();
        let text = text.trim_end_matches("f64").trim_end_matches("f32");
        let (mantissa, exponent) = match text.find(['e', 'E']) {
            Some(at) => (&text[..at], text[at + 1..].parse::<i32>().ok()?),
            None => (text, 0),
        };
        let (int_part, frac_part) = match mantissa.find('.') {
            // trailing zeros of the fraction do not change the value; dropped,
            // they do not count against the `i128` digits
            Some(at) => (&mantissa[..at], mantissa[at + 1..].trim_end_matches('0')),
            None => (mantissa, ""),
        };
        if int_part.is_empty() && !mantissa.contains(|c: char| c.is_ascii_digit()) {
            return None;
        }
        let digits = format!("{int_part}{frac_part}");
        if !digits.chars().all(|c| c.is_ascii_digit()) {
            return None;
        }
        // all zeros trim to nothing, which is the number zero; more digits
        // than `i128` holds is out of range, never silently zero
        let significant = digits.trim_start_matches('0');
        let num: i128 = if significant.is_empty() {
            0
        } else {
            significant.parse().ok()?
        };
        let scale = exponent.checked_sub(i32::try_from(frac_part.len()).ok()?)?;
        if scale.abs() > 30 {
            return None;
        }
        let pow = 10i128.checked_pow(scale.unsigned_abs())?;
        if scale >= 0 {
            Rational::new(num.checked_mul(pow)?, 1)
        } else {
            Rational::new(num, pow)
        }
    }
}

impl fmt::Display for Rational {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.den == 1 {
            write!(f, "{}", self.num)
        } else {
            write!(f, "{}/{}", self.num, self.den)
        }
    }
}

/// A parameter, or one member of an array parameter.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct Symbol {
    /// Index into the model's parameter list.
    pub param: usize,
    /// Index into an array parameter (`l[2]`: `Some(2)`); `None` for a scalar parameter.
    pub index: Option<usize>,
}

/// A product of symbols with integer (possibly negative) powers, sorted.
pub type Monomial = Vec<(Symbol, i32)>;

/// A sum of monomials with exact rational coefficients; zero terms are never stored.
#[derive(Debug, Clone, Default, PartialEq, Eq, Hash)]
pub struct Poly {
    terms: BTreeMap<Monomial, Rational>,
}

impl Poly {
    pub fn zero() -> Poly {
        Poly::default()
    }

    pub fn constant(c: Rational) -> Poly {
        let mut p = Poly::zero();
        if !c.is_zero() {
            p.terms.insert(Vec::new(), c);
        }
        p
    }

    pub fn symbol(s: Symbol) -> Poly {
        let mut p = Poly::zero();
        p.terms.insert(vec![(s, 1)], Rational::ONE);
        p
    }

    pub fn is_zero(&self) -> bool {
        self.terms.is_empty()
    }

    /// The single term `c * monomial`, if the polynomial has exactly one.
    pub fn as_term(&self) -> Option<(&Monomial, Rational)> {
        if self.terms.len() == 1 {
            self.terms.iter().next().map(|(m, c)| (m, *c))
        } else {
            None
        }
    }

    pub fn terms(&self) -> impl Iterator<Item = (&Monomial, Rational)> {
        self.terms.iter().map(|(m, c)| (m, *c))
    }

    /// Every symbol that occurs, with the powers it occurs with.
    pub fn symbols(&self) -> impl Iterator<Item = (Symbol, i32)> + '_ {
        self.terms.keys().flat_map(|m| m.iter().copied())
    }

    /// The value in `f64` with each symbol replaced by `value(symbol)`
    /// (defaults at compile time, the fuzz test's oracle).
    pub fn eval(&self, value: impl Fn(Symbol) -> f64) -> f64 {
        self.terms
            .iter()
            .map(|(mono, c)| {
                let factor: f64 = mono.iter().map(|(s, p)| value(*s).powi(*p)).product();
                c.to_f64() * factor
            })
            .sum()
    }

    /// The sum of the magnitudes of the terms at `value`: the scale on which
    /// a value that cancels is compared (the tests' central differences).
    #[cfg(test)]
    pub fn magnitude(&self, value: impl Fn(Symbol) -> f64) -> f64 {
        self.terms
            .iter()
            .map(|(mono, c)| {
                let factor: f64 = mono.iter().map(|(s, p)| value(*s).powi(*p)).product();
                (c.to_f64() * factor).abs()
            })
            .sum()
    }

    pub fn neg(&self) -> Poly {
        Poly {
            terms: self
                .terms
                .iter()
                .map(|(m, c)| (m.clone(), c.neg()))
                .collect(),
        }
    }

    pub fn add_assign(&mut self, o: &Poly) -> Result<(), Overflow> {
        for (m, c) in &o.terms {
            let sum = self
                .terms
                .get(m)
                .copied()
                .unwrap_or(Rational::ZERO)
                .add(*c)?;
            if sum.is_zero() {
                self.terms.remove(m);
            } else {
                self.terms.insert(m.clone(), sum);
            }
        }
        Ok(())
    }

    pub fn add(&self, o: &Poly) -> Result<Poly, Overflow> {
        let mut p = self.clone();
        p.add_assign(o)?;
        Ok(p)
    }

    #[cfg(test)]
    pub fn sub(&self, o: &Poly) -> Result<Poly, Overflow> {
        self.add(&o.neg())
    }

    pub fn mul(&self, o: &Poly) -> Result<Poly, Overflow> {
        let mut p = Poly::zero();
        for (ma, ca) in &self.terms {
            for (mb, cb) in &o.terms {
                let mut single = Poly::zero();
                single.terms.insert(mul_monomials(ma, mb)?, ca.mul(*cb)?);
                p.add_assign(&single)?;
            }
        }
        Ok(p)
    }

    /// The partial derivative with respect to `s`, exactly: each term
    /// `c * s^p * rest` becomes `c*p * s^(p-1) * rest` (a negative power
    /// included, `d/ds s^-1 = -s^-2`), the others vanish. Terms stay distinct
    /// (lowering the power of `s` maps distinct monomials to distinct ones),
    /// so the result is collected as `self` is.
    pub fn derivative(&self, s: Symbol) -> Result<Poly, Overflow> {
        let mut d = Poly::zero();
        for (mono, c) in &self.terms {
            let Some(at) = mono.iter().position(|(t, _)| *t == s) else {
                continue;
            };
            let power = mono[at].1;
            let lowered = power.checked_sub(1).ok_or(Overflow)?;
            let mut rest = mono.clone();
            if lowered == 0 {
                rest.remove(at);
            } else {
                rest[at].1 = lowered;
            }
            let coef = c.mul(Rational::integer(i64::from(power)))?;
            d.terms.insert(rest, coef);
        }
        Ok(d)
    }

    /// `self / o` when `o` is a single term (a monomial times a nonzero
    /// rational); `None` otherwise (division by a sum is not a polynomial).
    pub fn div(&self, o: &Poly) -> Result<Option<Poly>, Overflow> {
        let Some((mono, coef)) = o.as_term() else {
            return Ok(None);
        };
        let Some(inv) = Rational::ONE.div(coef)? else {
            return Ok(None);
        };
        let inverse: Monomial = mono
            .iter()
            .map(|(s, p)| p.checked_neg().map(|p| (*s, p)).ok_or(Overflow))
            .collect::<Result<_, _>>()?;
        let mut recip = Poly::zero();
        recip.terms.insert(inverse, inv);
        self.mul(&recip).map(Some)
    }
}

fn mul_monomials(a: &Monomial, b: &Monomial) -> Result<Monomial, Overflow> {
    let mut powers: BTreeMap<Symbol, i32> = BTreeMap::new();
    for (s, p) in a.iter().chain(b.iter()) {
        let power = powers.entry(*s).or_insert(0);
        *power = power.checked_add(*p).ok_or(Overflow)?;
    }
    Ok(powers.into_iter().filter(|(_, p)| *p != 0).collect())
}

#[cfg(test)]
mod tests {
    use super::{Overflow, Poly, Rational, Symbol};

    fn s(param: usize) -> Poly {
        Poly::symbol(Symbol { param, index: None })
    }

    #[test]
    fn decimal_literals_are_exact() {
        assert_eq!(Rational::parse_decimal("49_340.0"), Rational::new(49340, 1));
        assert_eq!(Rational::parse_decimal("2.5e-3"), Rational::new(1, 400));
        assert_eq!(Rational::parse_decimal("0.1"), Rational::new(1, 10));
        assert_eq!(Rational::parse_decimal("7"), Rational::new(7, 1));
        assert_eq!(Rational::parse_decimal("1E2f64"), Rational::new(100, 1));
        assert_eq!(Rational::parse_decimal("abc"), None);
        assert_eq!(Rational::parse_decimal("000.0"), Some(Rational::ZERO));
        assert_eq!(Rational::parse_decimal(".50"), Rational::new(1, 2));
        assert_eq!(Rational::parse_decimal("."), None);
        let near_max = format!("{}.000", "9".repeat(38));
        assert!(Rational::parse_decimal(&near_max).is_some());
        // more digits than `i128` holds: out of range, not zero
        assert_eq!(Rational::parse_decimal(&"9".repeat(60)), None);
        assert_eq!(Rational::parse_decimal("1.5e-2147483648"), None);
    }

    #[test]
    fn the_most_negative_i128_is_never_built() {
        assert_eq!(Rational::new(i128::MIN, 1), None);
        assert_eq!(Rational::new(1, i128::MIN), None);
        let big = Rational::integer(i64::MIN);
        // (-2^63)^2 = 2^126 fits; times -2 it is exactly i128::MIN: overflow
        let square = big.mul(big).unwrap_or(Rational::ZERO);
        assert_eq!(square.mul(Rational::integer(-2)), Err(Overflow));
        assert_eq!(Rational::ONE.div(Rational::ZERO), Ok(None));
    }

    #[test]
    fn like_terms_collect_and_cancel() -> Result<(), Overflow> {
        let a = s(0);
        let b = s(1);
        let sum = a.add(&b)?.sub(&a)?;
        assert_eq!(sum, b);
        let square = a.add(&b)?.mul(&a.add(&b)?)?;
        // (a + b)^2 = a^2 + 2ab + b^2: three terms, middle coefficient 2
        assert_eq!(square.terms().count(), 3);
        let ab = a.mul(&b)?;
        let two_ab = square.sub(&a.mul(&a)?)?.sub(&b.mul(&b)?)?;
        assert_eq!(two_ab, ab.add(&ab)?);
        Ok(())
    }

    fn member(param: usize, index: usize) -> Symbol {
        Symbol {
            param,
            index: Some(index),
        }
    }

    fn r(num: i128, den: i128) -> Poly {
        Poly::constant(Rational::new(num, den).unwrap_or(Rational::ZERO))
    }

    #[test]
    fn derivatives_are_exact_and_collected() -> Result<(), Overflow> {
        let (a, b) = (s(0), s(1));
        let sa = Symbol {
            param: 0,
            index: None,
        };
        // d/da (3/2 a^2 b - a + b) = 3 a b - 1
        let p = r(3, 2).mul(&a)?.mul(&a)?.mul(&b)?.sub(&a)?.add(&b)?;
        let expected = r(3, 1).mul(&a)?.mul(&b)?.sub(&r(1, 1))?;
        assert_eq!(p.derivative(sa)?, expected);
        // a divisor: d/da (b / a) = -b / a^2, d/da a^-3 = -3 a^-4
        let q = b.div(&a)?.ok_or(Overflow)?;
        let a2 = a.mul(&a)?;
        assert_eq!(q.derivative(sa)?, b.div(&a2)?.ok_or(Overflow)?.neg());
        let inv3 = r(1, 1).div(&a2.mul(&a)?)?.ok_or(Overflow)?;
        let inv4 = r(1, 1).div(&a2.mul(&a2)?)?.ok_or(Overflow)?;
        assert_eq!(inv3.derivative(sa)?, r(-3, 1).mul(&inv4)?);
        // a term without the symbol, a constant and zero vanish
        assert!(b.derivative(sa)?.is_zero());
        assert!(r(7, 3).derivative(sa)?.is_zero());
        assert!(Poly::zero().derivative(sa)?.is_zero());
        // array members are symbols of their own: d/dl[1] (l[0] l[1]) = l[0]
        let (l0, l1) = (Poly::symbol(member(2, 0)), Poly::symbol(member(2, 1)));
        assert_eq!(l0.mul(&l1)?.derivative(member(2, 1))?, l0);
        assert!(l0.derivative(member(2, 1))?.is_zero());
        // a power at the bound of `i32`: its derivative's exponent does not fit
        let mut extreme = Poly::zero();
        extreme.terms.insert(vec![(sa, i32::MIN)], Rational::ONE);
        assert_eq!(extreme.derivative(sa), Err(Overflow));
        Ok(())
    }

    /// Random Laurent polynomials in two scalars and an array member:
    /// `d/ds` evaluated matches the central difference of the evaluated
    /// polynomial to 1e-6 relative, for each symbol.
    #[test]
    fn derivatives_match_central_differences() {
        use proptest::prelude::*;
        use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};
        let symbols = [s(0), s(1), Poly::symbol(member(2, 1))];
        let ids = [
            Symbol {
                param: 0,
                index: None,
            },
            Symbol {
                param: 1,
                index: None,
            },
            member(2, 1),
        ];
        let term = (
            -20i128..=20,
            1i128..=8,
            proptest::collection::vec(-3i32..=3, 3),
        );
        let strategy = (
            proptest::collection::vec(term, 1..=5),
            proptest::collection::vec(0.3f64..4.0, 3),
        );
        let config = Config {
            cases: 256,
            failure_persistence: None,
            ..Config::default()
        };
        let rng = TestRng::from_seed(RngAlgorithm::ChaCha, &[11; 32]);
        let mut runner = TestRunner::new_with_rng(config, rng);
        let result = runner.run(&strategy, |(terms, values)| {
            let mut p = Poly::zero();
            for (num, den, powers) in &terms {
                let mut t = r(*num, *den);
                for (sym, power) in symbols.iter().zip(powers) {
                    for _ in 0..power.unsigned_abs() {
                        t = if *power > 0 {
                            t.mul(sym)
                        } else {
                            t.div(sym).map(|q| q.unwrap_or_default())
                        }
                        .map_err(|_| TestCaseError::fail("overflow"))?;
                    }
                }
                p.add_assign(&t)
                    .map_err(|_| TestCaseError::fail("overflow"))?;
            }
            for (k, id) in ids.iter().enumerate() {
                let at = |x: f64| {
                    p.eval(|sym| {
                        let i = ids.iter().position(|t| *t == sym).unwrap_or(0);
                        if i == k { x } else { values[i] }
                    })
                };
                let d = p
                    .derivative(*id)
                    .map_err(|_| TestCaseError::fail("overflow"))?;
                let exact = d.eval(|sym| values[ids.iter().position(|t| *t == sym).unwrap_or(0)]);
                let h = 1e-5 * values[k];
                let central = (at(values[k] + h) - at(values[k] - h)) / (2.0 * h);
                // the terms' own magnitudes: a sum that cancels is compared on their scale
                let scale = d
                    .magnitude(|sym| values[ids.iter().position(|t| *t == sym).unwrap_or(0)])
                    .max(1e-300);
                prop_assert!(
                    (exact - central).abs() <= 1e-6 * scale,
                    "d/d{:?} of {:?}: {} vs {}",
                    id,
                    p,
                    exact,
                    central
                );
            }
            Ok(())
        });
        if let Err(e) = result {
            panic!("{e}");
        }
    }

    #[test]
    fn division_by_a_term_gives_negative_powers() -> Result<(), Overflow> {
        let a = s(0);
        let b = s(1);
        let q = a.div(&b)?.ok_or(Overflow)?;
        assert_eq!(q.mul(&b)?, a);
        assert!(a.div(&a.add(&b)?)?.is_none());
        assert!(a.div(&Poly::zero())?.is_none());
        Ok(())
    }
}
