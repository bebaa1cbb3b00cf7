//! `rotorsim render` end to end on the software adapter, and its bad-input errors.

use std::process::Command;

fn rotorsim(args: &[&str]) -> (bool, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_rotorsim"))
        .args(args)
        .env("ROTORSIM_ADAPTER", "software")
        .output()
        .expect("run rotorsim");
    (
        out.status.success(),
        format!(
            "{}{}",
            String::from_utf8_lossy(&out.stdout),
            String::from_utf8_lossy(&out.stderr)
        ),
    )
}

#[test]
fn render_writes_a_png_of_the_requested_size() {
    let dir = crate::common::Scratch::new("render-cli");
    let path = dir.join("render.png");
    let p = path.to_str().expect("utf8");
    let args = [
        "render", "--width", "320", "--height", "200", "--camera", "ground", "--forces", "--out", p,
    ];
    // An existing file (a recording given as --out by mistake) is kept unless --force.
    std::fs::write(&path, "a recording\n").expect("write");
    let (ok, out) = rotorsim(&args);
    assert!(
        !ok && out.contains("exists") && out.contains("--force"),
        "{out}"
    );
    assert_eq!(
        std::fs::read_to_string(&path).expect("kept"),
        "a recording\n"
    );
    let (ok, out) = rotorsim(&[&args[..], &["--force"]].concat());
    assert!(ok, "{out}");
    let img = image::open(&path).expect("png").to_rgba8();
    assert_eq!(img.dimensions(), (320, 200));
    // Not a blank frame: the image has many distinct colours (sky, ground, course, aircraft).
    let mut colours: Vec<[u8; 4]> = img.pixels().map(|p| p.0).collect();
    colours.sort_unstable();
    colours.dedup();
    assert!(colours.len() > 500, "only {} colours", colours.len());
}

#[test]
fn bad_render_arguments_list_the_valid_names() {
    let (ok, out) = rotorsim(&["render", "--course", "slalom", "--out", "x.png"]);
    assert!(
        !ok && out.contains("vertical-remask") && out.contains("accel-decel"),
        "{out}"
    );
    let (ok, out) = rotorsim(&["render", "--camera", "drone", "--out", "x.png"]);
    assert!(!ok && out.contains("chase, cockpit, ground"), "{out}");
    let (ok, out) = rotorsim(&["render", "--width", "0", "--out", "x.png"]);
    assert!(!ok && out.contains("width"), "{out}");
    let (ok, out) = rotorsim(&["render", "--width", "100000", "--out", "x.png"]);
    assert!(
        !ok && out.contains("16384") && out.contains("100000"),
        "{out}"
    );
    let (ok, out) = rotorsim(&[
        "render",
        "--width",
        "64",
        "--height",
        "64",
        "--out",
        "/nonexistent/dir/f.png",
    ]);
    assert!(!ok && out.contains("/nonexistent/dir/f.png"), "{out}");
    let (ok, out) = rotorsim(&["render", "--adapter", "quantum", "--out", "x.png"]);
    assert!(!ok && out.contains("auto, gpu, software"), "{out}");
}
