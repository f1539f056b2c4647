use sim_core::linear::*;
use sim_core::trim::*;
fn main() {
    let p = sim_core::config::load(std::path::Path::new("configs/psh.toml")).expect("config");
    let kt: f64 = std::env::args().nth(1).map(|s| s.parse().unwrap()).unwrap_or(115.0);
    let t = trim(&p, &TrimCondition::level(kt, 90.0), None, &TrimOptions::default()).expect("trim");
    let t0 = std::time::Instant::now();
    let lm = linearize(&p, &t, 24).expect("lin");
    println!("linearize {:.1} ms", t0.elapsed().as_secs_f64() * 1e3);
    let full: Vec<_> = lm.a.clone().complex_eigenvalues().iter().map(|c| format!("{:.3}{:+.3}i", c.re, c.im)).collect();
    println!("full eig: {:?}", full);
    for dof in [6, 10, 11, 15] {
        let (a, _b, _n) = lm.reduced(dof).expect("red");
        let e: Vec<_> = a.clone().complex_eigenvalues().iter().map(|c| format!("{:.3}{:+.3}i", c.re, c.im)).collect();
        println!("{dof}-dof: {:?}", e);
    }
    let (a, b, _) = lm.reduced(6).unwrap();
    for m in modes(&a, kt * 1.688) { println!("{:24} {:+.4} {:+.4}i wn {:.3} zeta {:.3} T {:?}", m.name, m.real, m.imag, m.frequency_rad_s, m.damping_ratio, m.period_s); }
    for m in modes(&a, kt*1.688) { let v: Vec<String> = m.eigenvector.iter().map(|c| format!("{:.3}", c.norm())).collect(); println!("{} {:?}", m.name, v); }
    println!("A=\n{:.4}", a);
    println!("B=\n{:.4}", b);
}
#[allow(dead_code)]
fn extra() {}
