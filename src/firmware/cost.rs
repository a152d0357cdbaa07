//! Operations per evaluation of a record in range, counted from the evaluator's code
//! (`fogcal_eval.c`, `rate_unchecked`): what a sample costs on a float-only FPU.

use super::record::{EvalBlock, RecordTrend};

/// Floating-point operations of one evaluation.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Operations {
    /// Multiplications.
    pub mul: usize,
    /// Additions and subtractions.
    pub add: usize,
    /// Divisions.
    pub div: usize,
    /// `expf` calls.
    pub exp: usize,
    /// `asinf` calls (the physical trend).
    pub asin: usize,
}

/// Clenshaw's sum of `n` terms: `x2 = x + x`, then `n − 1` steps of
/// `x2·b1 + c − b2`, then `x·b1 + c0 − b2`.
fn clenshaw(n: usize) -> Operations {
    Operations {
        mul: n,
        add: 1 + 2 * n,
        div: 0,
        exp: 0,
        asin: 0,
    }
}

impl Operations {
    fn plus(self, o: Self) -> Self {
        Self {
            mul: self.mul + o.mul,
            add: self.add + o.add,
            div: self.div + o.div,
            exp: self.exp + o.exp,
            asin: self.asin + o.asin,
        }
    }

    /// The operations of evaluating `e` at one in-range input.
    pub fn of(e: &EvalBlock) -> Self {
        let n = e.neurons.len();
        // Network coordinates; per neuron d0, d1, r2 = d0·d0 + d1·d1, b²·r2, expf,
        // w·φ + acc; then the output bias.
        let mut ops = Self {
            mul: 4 * n,
            add: 2 + 4 * n + 1,
            div: 2,
            exp: n,
            asin: 0,
        };
        if let Some(RecordTrend::Physical(t)) = &e.trend {
            let n = t.degree + 1;
            // The T scaling (2T − sum)/width; u0, kd, kg by Clenshaw; z = (u − u0)/kd,
            // its two comparisons and clamp, asinf(z)/kg; the nominal term
            // (u − u0_nom)/K0 subtracted; trend + network.
            ops = ops.plus(Self {
                mul: 1,
                add: 1 + 1 + 2 + 1,
                div: 1 + 1 + 1 + 1,
                exp: 0,
                asin: 1,
            });
            for _ in 0..3 {
                ops = ops.plus(clenshaw(n));
            }
        }
        if let Some(RecordTrend::Polynomial(t)) = &e.trend {
            let d = t.degree;
            // Two scalings (2x − sum)/width, a series along u per j, one along T, the
            // sum trend + network.
            ops = ops.plus(Self {
                mul: 2,
                add: 2 + 1,
                div: 2,
                exp: 0,
                asin: 0,
            });
            for j in 0..=d {
                ops = ops.plus(clenshaw(d - j + 1));
            }
            ops = ops.plus(clenshaw(d + 1));
        }
        // ω_c = (u − u0)/K0 added for the error target.
        if e.target == crate::model_file::Target::Error {
            ops = ops.plus(Self {
                mul: 0,
                add: 2,
                div: 1,
                exp: 0,
                asin: 0,
            });
        }
        ops
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::firmware::{ChebyshevTrend, Neuron, OutOfRange};
    use crate::model_file::Target;

    #[test]
    fn counts_a_degree_1_trend_and_one_neuron_as_the_c_code_does() {
        let e = EvalBlock {
            policy: OutOfRange::Clamp,
            target: Target::Error,
            range: [-1.0, 1.0, -1.0, 1.0],
            k0: 1.0,
            u0: 0.0,
            offset: [0.0; 2],
            half_range: [1.0; 2],
            b2: 1.0,
            output_bias: 0.0,
            trend: Some(RecordTrend::Polynomial(ChebyshevTrend {
                degree: 1,
                u_scale: [0.0, 2.0],
                t_scale: [0.0, 2.0],
                coefficients: vec![0.0; 3],
            })),
            neurons: vec![Neuron {
                centre: [0.0; 2],
                weight: 1.0,
            }],
        };
        // Counted by hand in fogcal_eval.c. x0, x1: 2 sub, 2 div. The neuron: d0, d1
        // (2 sub), d0·d0 + d1·d1 (2 mul, 1 add), b2·r2 (1 mul), w·expf + acc (1 mul,
        // 1 add, 1 expf). + bias: 1 add. Scalings 2x − sum, / width: 2 mul, 2 sub,
        // 2 div. Clenshaw of 2 terms: x + x, one step (1 mul, 2 add), the final
        // (1 mul, 2 add): 2 mul, 5 add; of 1 term: 1 mul, 3 add; along T, 2 terms:
        // 2 mul, 5 add. trend + network: 1 add. (u − u0)/K0 + y: 2 add, 1 div.
        assert_eq!(
            Operations::of(&e),
            Operations {
                mul: 4 + 2 + 2 + 1 + 2,
                add: 2 + 4 + 1 + 2 + 5 + 3 + 5 + 1 + 2,
                div: 2 + 2 + 1,
                exp: 1,
                asin: 0,
            }
        );
    }
}
