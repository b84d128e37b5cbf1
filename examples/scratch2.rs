use chaingrasp::model::*;
use chaingrasp::regions::*;
use chaingrasp::synthesis::*;
use chaingrasp::wrench::*;
fn main() {
    for a in std::env::args().skip(1) {
        let p = std::path::PathBuf::from(a);
        let m = match load_urdf(&p, &LoadOptions::default()) {
            Ok(m) => m,
            Err(e) => {
                println!("ERR {e}");
                continue;
            }
        };
        let posed = m.pose(&Configuration::new()).unwrap();
        let b = sample_boundary(&posed, default_spacing(&m)).unwrap();
        let ws = WrenchSpace::new(&posed, TorqueScale::Auto).unwrap();
        let t = WrenchTable::new(&ws, &b, 0.5).unwrap();
        let plan = ContactPlan::auto(&m);
        for method in [SearchMethod::Paper, SearchMethod::Random] {
            let t0 = std::time::Instant::now();
            let s = find_grasp(
                &t,
                &b,
                &plan,
                &SearchSettings {
                    method,
                    ..Default::default()
                },
            );
            let t1 = t0.elapsed();
            println!(
                "{} {:?}: found {} it {} Q {:?} facets {} in {:?}",
                p.display(),
                method,
                s.found,
                s.iterations,
                s.hull.quality,
                s.hull.facets.len(),
                t1
            );
            if s.found {
                for rule in [RegionRule::Paper, RegionRule::Primitive] {
                    let q = s.hull.quality.unwrap();
                    let t0 = std::time::Instant::now();
                    let r = contact_regions(&t, &b, &s.grasp, &s.hull, rule, q);
                    let t1 = t0.elapsed();
                    let v = verify_regions(&t, &r, q, 300, 1, &Default::default());
                    println!(
                        "  {:?} sizes {:?} in {:?}; verify {:?}",
                        rule,
                        r.iter().map(|x| x.indices.len()).collect::<Vec<_>>(),
                        t1,
                        v
                    );
                }
            }
        }
    }
}
