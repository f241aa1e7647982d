//! Solves a continuous algebraic Riccati equation given in a text file and prints X, for
//! comparison with other solvers (the pytest against scipy uses it).
//!
//! Input: `n m` on the first line, then the rows of A (n × n), B (n × m), Q (n × n) and
//! R (m × m), numbers separated by white space. Output: the rows of X, full precision.

use fin_lqr::riccati::solve;
use nalgebra::DMatrix;

fn main() {
    let Some(path) = std::env::args().nth(1) else {
        eprintln!("usage: care-solve MATRICES.txt");
        std::process::exit(2);
    };
    let text = match std::fs::read_to_string(&path) {
        Ok(t) => t,
        Err(e) => {
            eprintln!("care-solve: {path}: {e}");
            std::process::exit(2);
        }
    };
    let nums: Result<Vec<f64>, _> = text.split_whitespace().map(str::parse::<f64>).collect();
    let Ok(nums) = nums else {
        eprintln!("care-solve: {path}: not a list of numbers");
        std::process::exit(2);
    };
    if nums.len() < 2 {
        eprintln!("care-solve: {path}: missing sizes");
        std::process::exit(2);
    }
    let (n, m) = (nums[0] as usize, nums[1] as usize);
    let need = 2 + n * n + n * m + n * n + m * m;
    if nums.len() != need {
        eprintln!("care-solve: {path}: {} numbers where n = {n}, m = {m} need {need}", nums.len());
        std::process::exit(2);
    }
    let mut at = 2;
    let mut take = |r: usize, c: usize| {
        let mtx = DMatrix::from_row_slice(r, c, &nums[at..at + r * c]);
        at += r * c;
        mtx
    };
    let (a, b, q, r) = (take(n, n), take(n, m), take(n, n), take(m, m));
    match solve(&a, &b, &q, &r) {
        Ok(s) => {
            for i in 0..n {
                let row: Vec<String> = (0..n).map(|j| format!("{:e}", s.x[(i, j)])).collect();
                println!("{}", row.join(" "));
            }
            eprintln!("care-solve: relative residual {:e}", s.relative_residual);
        }
        Err(e) => {
            eprintln!("care-solve: {e}");
            std::process::exit(1);
        }
    }
}
