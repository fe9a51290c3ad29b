//! A dense 3-index tensor `T[i][j][k]` (row-major), for second derivatives.

/// A dense tensor of shape `[d0, d1, d2]`; `T[i][j][k]` with the first index the output
/// (torque) component.
#[derive(Clone, Debug, PartialEq)]
pub struct Tensor3 {
    shape: [usize; 3],
    data: Vec<f64>,
}

impl Tensor3 {
    /// A zero tensor.
    pub fn zeros(shape: [usize; 3]) -> Self {
        Tensor3 {
            shape,
            data: vec![0.0; shape[0] * shape[1] * shape[2]],
        }
    }

    /// The shape `[d0, d1, d2]`.
    pub fn shape(&self) -> [usize; 3] {
        self.shape
    }

    #[inline]
    fn index(&self, i: usize, j: usize, k: usize) -> usize {
        debug_assert!(i < self.shape[0] && j < self.shape[1] && k < self.shape[2]);
        (i * self.shape[1] + j) * self.shape[2] + k
    }

    /// `T[i][j][k]`.
    #[inline]
    pub fn get(&self, i: usize, j: usize, k: usize) -> f64 {
        self.data[self.index(i, j, k)]
    }

    /// Sets `T[i][j][k]`.
    #[inline]
    pub fn set(&mut self, i: usize, j: usize, k: usize, v: f64) {
        let idx = self.index(i, j, k);
        self.data[idx] = v;
    }

    /// Row-major data.
    pub fn as_slice(&self) -> &[f64] {
        &self.data
    }

    /// Row-major data, for filling whole rows `T[i][j][..]` at once.
    pub(crate) fn as_mut_slice(&mut self) -> &mut [f64] {
        &mut self.data
    }

    /// The slice `T[i]` as a `d1 x d2` matrix (allocates).
    pub fn matrix(&self, i: usize) -> nalgebra::DMatrix<f64> {
        nalgebra::DMatrix::from_fn(self.shape[1], self.shape[2], |j, k| self.get(i, j, k))
    }

    /// Nested vectors `[i][j][k]` (allocates; for JSON output).
    pub fn to_nested(&self) -> Vec<Vec<Vec<f64>>> {
        (0..self.shape[0])
            .map(|i| {
                (0..self.shape[1])
                    .map(|j| (0..self.shape[2]).map(|k| self.get(i, j, k)).collect())
                    .collect()
            })
            .collect()
    }

    pub(crate) fn all_finite(&self) -> bool {
        crate::algorithm::output_screen::all_finite(&self.data)
    }
}

#[cfg(test)]
mod tests {
    use super::Tensor3;

    /// Every position (in the four-lane body and in the remainder) and every non-finite kind
    /// is caught; signed zeros and the largest finite values are not.
    #[test]
    fn all_finite_finds_each_non_finite_entry() {
        let mut t = Tensor3::zeros([2, 3, 3]);
        t.data[1] = -0.0;
        t.data[2] = f64::MAX;
        t.data[3] = -f64::MAX;
        assert!(t.all_finite());
        for i in 0..t.data.len() {
            for bad in [f64::INFINITY, f64::NEG_INFINITY, f64::NAN] {
                let mut u = t.clone();
                u.data[i] = bad;
                assert!(!u.all_finite(), "entry {i} = {bad}");
            }
        }
    }
}
