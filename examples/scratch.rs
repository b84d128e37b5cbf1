//! Scratch loader check (not part of the project; will be removed).
use chaingrasp::model::*;
fn main() {
    for a in std::env::args().skip(1) {
        let p = std::path::PathBuf::from(a);
        match load_urdf(&p, &LoadOptions::default()) {
            Ok(m) => {
                let posed = m.pose(&Configuration::new()).unwrap();
                let b = sample_boundary(&posed, default_spacing(&m)).unwrap();
                println!(
                    "OK {}: {} bodies, normal {:?}, {} pts",
                    p.display(),
                    m.body_count(),
                    m.plane().normal.as_slice(),
                    b.len()
                );
                for (i, body) in m.bodies().iter().enumerate() {
                    println!(
                        "   {} links {:?} parent {:?} shapes {} points {}",
                        body.name,
                        body.links,
                        body.parent,
                        body.shapes.len(),
                        b.body_range(i).len()
                    );
                }
            }
            Err(e) => println!("ERR {e}"),
        }
    }
}
