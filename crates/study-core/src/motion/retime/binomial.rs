//! Binomial coefficients and their inverses as tables, for the Bernstein and Taylor forms of
//! the path's bounds ([`super::bounds`], [`super::taylor`]).

/// `C(n, k)` for `n ≤ 13`.
pub(super) const BIN: [[f64; 14]; 14] = {
    let mut b = [[0.0; 14]; 14];
    let mut n = 0;
    while n < 14 {
        b[n][0] = 1.0;
        let mut k = 1;
        while k <= n {
            b[n][k] = b[n - 1][k - 1] + if k < n { b[n - 1][k] } else { 0.0 };
            k += 1;
        }
        n += 1;
    }
    b
};

/// `1 / C(n, k)` for `n ≤ 13`.
pub(super) const INV_BIN: [[f64; 14]; 14] = {
    let mut b = [[0.0; 14]; 14];
    let mut n = 0;
    while n < 14 {
        let mut k = 0;
        while k <= n {
            b[n][k] = 1.0 / BIN[n][k];
            k += 1;
        }
        n += 1;
    }
    b
};
