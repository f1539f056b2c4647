//! Diagnostic: a quantity at the 16 corners of a cell.
fn main() {
    let a: Vec<String> = std::env::args().collect();
    let map = rotor_map::file::read(std::path::Path::new(&a[1])).unwrap();
    let ix: Vec<usize> = a[2..6].iter().map(|s| s.parse().unwrap()).collect();
    let k: usize = a[6].parse().unwrap();
    for c in 0..16 {
        let i: Vec<usize> = (0..4).map(|d| ix[d] + (c >> d & 1)).collect();
        println!("{:?}: {:.1}  (thrust {:.0})", i, map.node(i[0], i[1], i[2], i[3])[k], map.node(i[0], i[1], i[2], i[3])[6]);
    }
}
