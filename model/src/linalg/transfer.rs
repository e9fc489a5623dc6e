//! Repeated evaluations of `C (sI - A)^-1 B + D`: the modal form where it
//! pays and proves its accuracy, the Hessenberg form otherwise and at
//! every frequency the modal form refuses.

use nalgebra::{Complex, DMatrix};

use super::hessenberg_transfer::{HessenbergForm, Workspace, scaled_and_balanced};
use super::modal_transfer::ModalForm;

/// The forms of one checked system.
pub(crate) struct TransferForm {
    hessenberg: HessenbergForm,
    modal: Option<ModalForm>,
    shape: (usize, usize),
}

/// Scratch space of [`TransferForm::transfer`].
pub(crate) struct TransferWork {
    hessenberg: Workspace,
    out: Vec<Complex<f64>>,
}

impl TransferForm {
    /// The forms of `(A, B, C, D)` (`A - I` with `discrete`) for about
    /// `frequencies` evaluations: the modal form is built only when its
    /// `O(n)` evaluations save more than twice its extra `O(n^3)` setup.
    pub(crate) fn new(
        a: &DMatrix<f64>,
        b: &DMatrix<f64>,
        c: &DMatrix<f64>,
        d: &DMatrix<f64>,
        discrete: bool,
        frequencies: usize,
    ) -> Self {
        let (n, m, p) = (a.nrows() as f64, b.ncols() as f64, c.nrows() as f64);
        // flops a frequency: the Hessenberg elimination by rows or columns
        // against the modal sum; the modal setup (Schur form with vectors,
        // eigenvectors and their inverse) against the Hessenberg reduction
        let hessenberg = 4.0 * (m.min(p) + 1.0) * n * n + 8.0 * n * m * p;
        let modal = n * (10.0 + 6.0 * m * p);
        let extra = 12.0 * n * n * n;
        let worth = frequencies as f64 * (hessenberg - modal) > 2.0 * extra;
        let scaled = scaled_and_balanced(a, b, c, discrete);
        Self {
            modal: if worth {
                ModalForm::from_scaled(&scaled, d)
            } else {
                None
            },
            hessenberg: HessenbergForm::from_scaled(scaled, d),
            shape: (c.nrows(), b.ncols()),
        }
    }

    /// Scratch space for [`transfer`](Self::transfer).
    pub(crate) fn workspace(&self) -> TransferWork {
        TransferWork {
            hessenberg: self.hessenberg.workspace(),
            out: vec![Complex::new(0.0, 0.0); self.shape.0 * self.shape.1],
        }
    }

    /// The response at `s` (`z - 1` for a discrete system), `None` when `sI
    /// - A` is singular to working precision.
    pub(crate) fn transfer(
        &self,
        s: Complex<f64>,
        work: &mut TransferWork,
    ) -> Option<DMatrix<Complex<f64>>> {
        let (p, m) = self.shape;
        let out = self.transfer_into(s, work)?;
        Some(DMatrix::from_fn(p, m, |i, j| out[i * m + j]))
    }

    /// The modal form, when it was built.
    pub(crate) fn modal(&self) -> Option<&ModalForm> {
        self.modal.as_ref()
    }

    /// The response on the Hessenberg form alone, into the workspace.
    pub(crate) fn hessenberg_into<'w>(
        &self,
        s: Complex<f64>,
        work: &'w mut TransferWork,
    ) -> Option<&'w [Complex<f64>]> {
        self.hessenberg
            .transfer_into(s, &mut work.hessenberg, &mut work.out)
            .then_some(&work.out[..])
    }

    /// The modal response with its bound factor (see
    /// [`ModalForm::transfer_with_bound`]), into the workspace.
    pub(crate) fn modal_into<'w>(
        &self,
        s: Complex<f64>,
        work: &'w mut TransferWork,
    ) -> Option<(&'w [Complex<f64>], f64)> {
        let floor = self.modal.as_ref()?.transfer_with_bound(s, &mut work.out)?;
        Some((&work.out[..], floor))
    }

    /// [`transfer`](Self::transfer) without allocating: the response
    /// row-major (`p x m`) in the workspace.
    pub(crate) fn transfer_into<'w>(
        &self,
        s: Complex<f64>,
        work: &'w mut TransferWork,
    ) -> Option<&'w [Complex<f64>]> {
        let modal = self
            .modal
            .as_ref()
            .is_some_and(|modal| modal.transfer(s, &mut work.out));
        (modal
            || self
                .hessenberg
                .transfer_into(s, &mut work.hessenberg, &mut work.out))
        .then_some(&work.out[..])
    }
}
