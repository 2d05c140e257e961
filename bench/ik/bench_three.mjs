// three.js's CCDIKSolver on the comparison chains, headless in Node 20: one `updateOne` per
// target, from rest. The chain is a SkinnedMesh built in code: bones j0..j(N-1), the tip (the
// effector) and a target bone. Hinge links get three.js's own limit model: `limitation` (the
// axis) and `rotationMin`/`rotationMax` on that axis's Euler angle, [-pi/2, pi/2]; ball links get
// none. Writes one results file per chain for check.py.
//
//     node bench_three.mjs targets.json results/ [--iterations 100] [--variants ball hinge] [--clock cpu|wall]

import { readFileSync, writeFileSync, mkdirSync } from 'node:fs';
import { join } from 'node:path';
import { performance } from 'node:perf_hooks';
import { Bone, BufferGeometry, MeshBasicMaterial, Skeleton, SkinnedMesh, Vector3 } from 'three';
import { CCDIKSolver } from 'three/examples/jsm/animation/CCDIKSolver.js';

function option(name, fallback) {
	const i = process.argv.indexOf(name);
	if (i < 0) return fallback;
	const values = [];
	for (let k = i + 1; k < process.argv.length && !process.argv[k].startsWith('--'); k++) values.push(process.argv[k]);
	return values;
}

const [targetsPath, outDir] = process.argv.slice(2, 4);
if (!targetsPath || !outDir) {
	console.error('usage: node bench_three.mjs targets.json results/ [--iterations 100] [--variants ball hinge]');
	process.exit(1);
}
const iterations = Number(option('--iterations', ['100'])[0]);
const variants = option('--variants', ['ball', 'hinge']);
// cpu: the process's CPU time (user + system, robust on a loaded machine); wall: elapsed time.
const clock = option('--clock', ['cpu'])[0];
const now = clock === 'cpu'
	? () => { const u = process.cpuUsage(); return (u.user + u.system) / 1e3; }
	: () => performance.now();
const doc = JSON.parse(readFileSync(targetsPath, 'utf8'));
mkdirSync(outDir, { recursive: true });

function build(chain, variant) {
	const n = chain.joints;
	const bones = [];
	for (let i = 0; i <= n; i++) {
		const bone = new Bone();
		bone.name = i < n ? `j${i}` : 'tip';
		if (i > 0) {
			bone.position.fromArray(chain.link);
			bones[i - 1].add(bone);
		}
		bones.push(bone);
	}
	const target = new Bone();
	target.name = 'target';
	bones.push(target);
	const mesh = new SkinnedMesh(new BufferGeometry(), new MeshBasicMaterial());
	mesh.add(bones[0]);
	mesh.add(target);
	mesh.bind(new Skeleton(bones));
	const links = [];
	for (let i = n - 1; i >= 0; i--) {
		const link = { index: i };
		if (variant === 'hinge') {
			const axis = new Vector3().fromArray(chain.axes[i]);
			const [lo, hi] = chain.limits[i];
			link.limitation = axis;
			link.rotationMin = axis.clone().multiplyScalar(lo);
			link.rotationMax = axis.clone().multiplyScalar(hi);
		}
		links.push(link);
	}
	const ik = { target: n + 1, effector: n, links, iteration: iterations };
	return { bones, target, mesh, ik, solver: new CCDIKSolver(mesh, [ik]) };
}

for (const variant of variants) {
	for (const chain of doc.chains) {
		const n = chain.joints;
		const { bones, target, mesh, ik, solver } = build(chain, variant);
		const rotations = [];
		let elapsed = 0;
		for (const t of chain.targets.slice(0, 100)) { // warm the JIT up, untimed
			for (let i = 0; i < n; i++) bones[i].quaternion.set(0, 0, 0, 1);
			target.position.fromArray(t);
			mesh.updateMatrixWorld(true);
			solver.updateOne(ik);
		}
		for (const t of chain.targets) {
			for (let i = 0; i < n; i++) bones[i].quaternion.set(0, 0, 0, 1);
			target.position.fromArray(t);
			mesh.updateMatrixWorld(true);
			const t0 = now();
			solver.updateOne(ik);
			elapsed += now() - t0;
			rotations.push(bones.slice(0, n).map((b) => b.quaternion.toArray()));
		}
		const secondsPerSolve = elapsed / 1e3 / chain.targets.length;
		const out = { solver: `three.js CCD (${iterations} it)`, variant, joints: n, seconds_per_solve: secondsPerSolve, clock, rotations };
		writeFileSync(join(outDir, `three_${variant}_${n}.json`), JSON.stringify(out));
		console.log(`three.js CCD ${variant} ${n}: ${(secondsPerSolve * 1e6).toFixed(2)} us per solve over ${chain.targets.length} targets`);
	}
}
