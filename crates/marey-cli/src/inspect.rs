//! `marey inspect`: what a file holds: its skeleton tree with node indices, clips (duration,
//! tracks, key counts, interpolation kinds), skins, meshes, and every warning.

use std::io::Write;
use std::path::Path;

use anyhow::Result;
use marey::f64::anim::{Clip, Interpolation};

use crate::{display_name, load};

/// Track statistics of one channel kind of a clip.
#[derive(Default)]
struct Channel {
    tracks: usize,
    keys: usize,
    step: usize,
    linear: usize,
    cubic: usize,
}

impl Channel {
    fn add(&mut self, keys: usize, interpolation: Interpolation) {
        self.tracks += 1;
        self.keys += keys;
        match interpolation {
            Interpolation::Step => self.step += 1,
            Interpolation::Linear => self.linear += 1,
            Interpolation::CubicSpline => self.cubic += 1,
        }
    }

    fn describe(&self, what: &str) -> String {
        if self.tracks == 0 {
            return format!("{what}: none");
        }
        let mut kinds = Vec::new();
        for (n, k) in [
            (self.step, "STEP"),
            (self.linear, "LINEAR"),
            (self.cubic, "CUBICSPLINE"),
        ] {
            if n > 0 {
                kinds.push(format!("{n} {k}"));
            }
        }
        format!(
            "{what}: {} tracks, {} keys ({})",
            self.tracks,
            self.keys,
            kinds.join(", ")
        )
    }
}

fn clip_lines(clip: &Clip) -> Vec<String> {
    let (mut t, mut r, mut s, mut w) = (
        Channel::default(),
        Channel::default(),
        Channel::default(),
        Channel::default(),
    );
    for j in 0..clip.num_joints() {
        if let Some(tr) = clip.translation(j) {
            t.add(tr.times().len(), tr.interpolation());
        }
        if let Some(tr) = clip.rotation(j) {
            r.add(tr.times().len(), tr.interpolation());
        }
        if let Some(tr) = clip.scale(j) {
            s.add(tr.times().len(), tr.interpolation());
        }
    }
    for m in clip.morph_tracks() {
        w.add(m.times().len(), m.interpolation());
    }
    let mut lines = vec![
        t.describe("translation"),
        r.describe("rotation"),
        s.describe("scale"),
    ];
    if w.tracks > 0 {
        lines.push(w.describe("morph weights"));
    }
    lines
}

/// Runs `marey inspect`.
pub fn run(path: &Path, out: &mut impl Write) -> Result<()> {
    let scene = load(path)?;
    let sk = &scene.skeleton;
    let n = sk.num_joints();
    let source = match scene.source {
        marey_io::Source::Gltf => "glTF 2.0".to_string(),
        marey_io::Source::Bvh { frame_time } => {
            format!(
                "BVH, frame time {frame_time} s ({:.3} fps)",
                1.0 / frame_time
            )
        }
    };
    writeln!(out, "{}: {source}", path.display())?;

    writeln!(out, "skeleton: {n} nodes")?;
    let mut depth = vec![0usize; n];
    for j in 0..n {
        if let Some(p) = sk.parent(j) {
            depth[j] = depth[p] + 1;
        }
        let raw = sk.raw_index(j);
        let mut tags = Vec::new();
        for mi in scene.mesh_instances.iter().filter(|m| m.node == raw) {
            match mi.skin {
                Some(s) => tags.push(format!("mesh {} skin {s}", mi.mesh)),
                None => tags.push(format!("mesh {}", mi.mesh)),
            }
        }
        let in_skins: Vec<String> = scene
            .skins
            .iter()
            .enumerate()
            .filter(|(_, s)| s.joints().contains(&j))
            .map(|(i, _)| i.to_string())
            .collect();
        if !in_skins.is_empty() {
            tags.push(format!("joint of skin {}", in_skins.join(", ")));
        }
        let tags = if tags.is_empty() {
            String::new()
        } else {
            format!("  [{}]", tags.join("; "))
        };
        writeln!(
            out,
            "  {}#{raw} {}{tags}",
            "  ".repeat(depth[j]),
            display_name(&scene, j)
        )?;
    }

    writeln!(out, "clips: {}", scene.clips.len())?;
    for (i, clip) in scene.clips.iter().enumerate() {
        writeln!(
            out,
            "  {i} {:?}: duration {:.6} s (keys from {:.6} s)",
            clip.name(),
            clip.duration(),
            clip.start()
        )?;
        for line in clip_lines(clip) {
            writeln!(out, "      {line}")?;
        }
    }

    writeln!(out, "skins: {}", scene.skins.len())?;
    for (i, skin) in scene.skins.iter().enumerate() {
        let joints: Vec<String> = skin
            .joints()
            .iter()
            .map(|&j| format!("#{}", sk.raw_index(j)))
            .collect();
        writeln!(
            out,
            "  {i} {:?}: {} joints: {}",
            skin.name(),
            joints.len(),
            joints.join(" ")
        )?;
    }

    writeln!(out, "meshes: {}", scene.meshes.len())?;
    for (i, mesh) in scene.meshes.iter().enumerate() {
        let vertices: usize = mesh.primitives.iter().map(|p| p.vertex_count).sum();
        let skinned = mesh
            .primitives
            .iter()
            .filter(|p| !p.joints.is_empty() && !p.weights.is_empty())
            .count();
        let morphs = mesh
            .primitives
            .iter()
            .map(|p| p.morph_targets)
            .max()
            .unwrap_or(0);
        writeln!(
            out,
            "  {i} {:?}: {} primitives, {vertices} vertices, {skinned} with joints and weights, {morphs} morph targets",
            mesh.name,
            mesh.primitives.len(),
        )?;
    }

    let names = repeated_names(&scene);
    writeln!(out, "warnings: {}", scene.warnings.len() + names.len())?;
    for w in scene.warnings.iter().chain(&names) {
        writeln!(out, "  {}", w.replace('\n', " "))?;
    }
    Ok(())
}

/// One warning per name that several nodes share, saying which node the name picks (marey-io's
/// rule: the one skin joint among them) or that only `#N` tells them apart.
fn repeated_names(scene: &marey_io::Scene) -> Vec<String> {
    let sk = &scene.skeleton;
    scene
        .repeated_names()
        .into_iter()
        .map(|(name, nodes)| {
            let list: Vec<String> = nodes.iter().map(|n| format!("#{n}")).collect();
            let (last, rest) = list.split_last().expect("a repeated name has two nodes");
            let shared = format!(
                "name {name:?} shared by nodes {} and {last}",
                rest.join(", ")
            );
            match scene.find_joint(&name) {
                Ok(j) => format!(
                    "{shared}: the name picks the skin joint #{}; give the others as #N",
                    sk.raw_index(j)
                ),
                Err(_) => format!("{shared}: the name is ambiguous; give them as #N"),
            }
        })
        .collect()
}
