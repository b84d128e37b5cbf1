//! The shipped gallery pictures (`models/gallery/`, regenerated with `chaingrasp analyze
//! models/NAME.urdf --svg models/gallery/NAME.svg`): no two contact tags of one panel overlap.
use std::path::PathBuf;

/// The box a centred tag covers, as the renderer estimates text: 0.6 em a character, 1 em tall.
fn tag_box(node: roxmltree::Node) -> (f64, f64, f64, f64) {
    let num = |a: &str| node.attribute(a).unwrap().parse::<f64>().unwrap();
    let (x, y, font) = (num("x"), num("y"), num("font-size"));
    let w = 0.6 * font * node.text().unwrap_or("").trim().chars().count() as f64 / 2.0;
    // `y` is the baseline, 0.35 em below the tag's centre.
    let cy = y - 0.35 * font;
    (x - w, cy - font / 2.0, x + w, cy + font / 2.0)
}

/// The gallery's pictures: each SVG's path and text.
fn gallery_svgs() -> Vec<(PathBuf, String)> {
    let dir = PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/models/gallery"));
    let mut svgs = vec![];
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "svg") {
            let text = std::fs::read_to_string(&path).unwrap();
            svgs.push((path, text));
        }
    }
    svgs
}

#[test]
fn contact_tags_in_the_gallery_never_overlap() {
    let mut pictures = 0;
    for (path, text) in gallery_svgs() {
        pictures += 1;
        let doc = roxmltree::Document::parse(&text).unwrap();
        let groups = doc
            .descendants()
            .filter(|n| n.attribute("class") == Some("tags"));
        for g in groups {
            let boxes: Vec<_> = g
                .children()
                .filter(|n| n.has_tag_name("text"))
                .map(tag_box)
                .collect();
            assert!(!boxes.is_empty(), "{}", path.display());
            for (i, a) in boxes.iter().enumerate() {
                for b in &boxes[..i] {
                    let overlap = a.0 < b.2 && b.0 < a.2 && a.1 < b.3 && b.1 < a.3;
                    assert!(
                        !overlap,
                        "{}: tags at {a:?} and {b:?} overlap",
                        path.display()
                    );
                }
            }
        }
    }
    assert!(pictures >= 10);
}

/// Every panel's caption fits the panel's width, as the renderer estimates text (0.6 em a
/// character): the median floor's caption once ran past the panel's edge.
#[test]
fn panel_captions_in_the_gallery_fit_their_panels() {
    let mut captions = 0;
    for (path, text) in gallery_svgs() {
        let doc = roxmltree::Document::parse(&text).unwrap();
        for panel in doc
            .descendants()
            .filter(|n| n.attribute("class") == Some("panel"))
        {
            let frame = panel.children().find(|n| n.has_tag_name("rect")).unwrap();
            let width: f64 = frame.attribute("width").unwrap().parse().unwrap();
            // The caption is the text drawn right after its panel.
            let next = panel.next_siblings().skip(1).find(|n| n.is_element());
            if let Some(caption) = next.filter(|n| n.has_tag_name("text")) {
                let font: f64 = caption.attribute("font-size").unwrap().parse().unwrap();
                let line = caption.text().unwrap_or("").trim();
                let estimate = 0.6 * font * line.chars().count() as f64;
                assert!(
                    estimate <= width,
                    "{}: caption {line:?} is about {estimate:.0} wide in a panel {width} wide",
                    path.display()
                );
                captions += 1;
            }
        }
    }
    assert!(captions >= 15, "{captions} captions");
}
