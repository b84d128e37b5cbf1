// The spatial page: draws the picture's JSON (the element #picture-data) with three.js, which the
// page carries inline (the global THREE), and turns it with the mouse. Coordinates are the URDF
// world frame, z up, as in the SVG's views. Nothing is fetched.
"use strict";
(function () {
  const data = JSON.parse(document.getElementById("picture-data").textContent);
  const stage = document.getElementById("stage");
  const canvas = document.getElementById("scene");
  const labels = document.getElementById("labels");
  const size = data.size > 0 ? data.size : 1;

  let renderer;
  try {
    // preserveDrawingBuffer: the picture can be read back (a screenshot, the browser test).
    renderer = new THREE.WebGLRenderer({ canvas, antialias: true, preserveDrawingBuffer: true });
  } catch (e) {
    document.getElementById("nogl").hidden = false;
    document.body.dataset.state = "no-webgl";
    return;
  }
  renderer.setPixelRatio(window.devicePixelRatio || 1);
  renderer.setClearColor(0xfbfbfb);

  const scene = new THREE.Scene();
  const camera = new THREE.PerspectiveCamera(30, 1, size / 1000, size * 100);
  camera.up.set(0, 0, 1);
  scene.add(camera);
  scene.add(new THREE.AmbientLight(0xffffff, 1.2));
  // The light rides with the camera, from the viewer's upper left as in the SVG.
  const light = new THREE.DirectionalLight(0xffffff, 2.0);
  light.position.set(-0.35, 0.45, 0.82);
  camera.add(light);

  const box = new THREE.Box3();
  const grow = (p) => box.expandByPoint(new THREE.Vector3(p[0], p[1], p[2]));

  for (const body of data.bodies) {
    const g = new THREE.BufferGeometry();
    g.setAttribute("position", new THREE.Float32BufferAttribute(body.positions, 3));
    // Not indexed: every triangle has its own corners, so these normals are the faces' (flat
    // shading); both sides are lit alike, since dataset meshes wind some triangles inward.
    g.computeVertexNormals();
    g.computeBoundingBox();
    if (body.positions.length) box.union(g.boundingBox);
    const surface = new THREE.Mesh(
      g,
      new THREE.MeshLambertMaterial({
        color: body.tint,
        side: THREE.DoubleSide,
        // Pushed back a little, so that the creases, dots and arrows on it are not buried.
        polygonOffset: true,
        polygonOffsetFactor: 1,
        polygonOffsetUnits: 1,
      })
    );
    surface.name = body.name;
    scene.add(surface);
    // Creases as in the SVG: faces meeting at more than 40 degrees, and open borders.
    const edges = new THREE.LineSegments(
      new THREE.EdgesGeometry(g, 40),
      new THREE.LineBasicMaterial({ color: 0x303030, transparent: true, opacity: 0.55 })
    );
    scene.add(edges);
  }

  for (const a of data.axes) {
    const half = 0.12 * size;
    const from = new THREE.Vector3(...a.anchor).addScaledVector(new THREE.Vector3(...a.axis), -half);
    const to = new THREE.Vector3(...a.anchor).addScaledVector(new THREE.Vector3(...a.axis), half);
    const line = new THREE.Line(
      new THREE.BufferGeometry().setFromPoints([from, to]),
      new THREE.LineDashedMaterial({ color: 0x222222, dashSize: 0.02 * size, gapSize: 0.008 * size })
    );
    line.computeLineDistances();
    scene.add(line);
    const pin = new THREE.Mesh(
      new THREE.SphereGeometry(0.008 * size, 12, 8),
      new THREE.MeshBasicMaterial({ color: 0xffffff })
    );
    pin.position.set(...a.anchor);
    scene.add(pin);
    if (a.prismatic) {
      const dir = new THREE.Vector3(...a.axis);
      const head = 0.03 * size;
      scene.add(new THREE.ArrowHelper(dir, to.clone().addScaledVector(dir, -head), head, 0x222222, head, head / 2));
    }
    grow(a.anchor);
  }

  // Each contact: a dot and its inward normal as an arrow that ends on the surface (the finger's
  // push), labelled at the arrow's tail.
  const tags = [];
  for (const c of data.contacts) {
    const point = new THREE.Vector3(...c.point);
    const normal = new THREE.Vector3(...c.normal).normalize();
    const length = 0.14 * size;
    const tail = point.clone().addScaledVector(normal, -length);
    scene.add(new THREE.ArrowHelper(normal, tail, length, c.colour, 0.035 * size, 0.018 * size));
    const dot = new THREE.Mesh(
      new THREE.SphereGeometry(0.011 * size, 16, 12),
      new THREE.MeshBasicMaterial({ color: c.colour })
    );
    dot.position.copy(point);
    scene.add(dot);
    grow(c.point);
    grow(tail.toArray());
    const tag = document.createElement("span");
    tag.textContent = c.name;
    tag.style.color = c.colour;
    labels.appendChild(tag);
    tags.push({ tag, point, normal, at: point.clone().addScaledVector(normal, -1.15 * length) });
  }

  // Each patch: its samples as dots in its contact's colour, lifted off the surface against the
  // inward normal by a little more than the drawing's decimation, so the surface does not hide them.
  const lift = 0.004 * size + data.decimation_cell;
  for (const patch of data.patches) {
    const n = patch.points.length / 3;
    const at = new Float32Array(3 * n);
    for (let i = 0; i < 3 * n; i++) at[i] = patch.points[i] - lift * (patch.normals[i] || 0);
    const g = new THREE.BufferGeometry();
    g.setAttribute("position", new THREE.Float32BufferAttribute(at, 3));
    const material = new THREE.PointsMaterial({
      color: patch.colour,
      size: patch.weakest ? 7 : 6,
      sizeAttenuation: false,
    });
    // Round dots, as the SVG's: the square sprite's corners are discarded (should a later three
    // name its shader chunks otherwise, the dots stay square).
    material.onBeforeCompile = (shader) => {
      shader.fragmentShader = shader.fragmentShader.replace(
        "#include <clipping_planes_fragment>",
        "if (length(gl_PointCoord - vec2(0.5)) > 0.5) discard;\n#include <clipping_planes_fragment>"
      );
    };
    scene.add(new THREE.Points(g, material));
    // Where to aim the finger: a circle on the surface round the patch's sample farthest inside
    // it, as wide as the slip it allows (a small one where it allows none), in the tangent plane.
    if (patch.aim) {
      const n = new THREE.Vector3(...patch.aim.normal).normalize();
      const at = new THREE.Vector3(...patch.aim.point).addScaledVector(n, -1.5 * lift);
      const t1 = new THREE.Vector3(Math.abs(n.x) < 0.9 ? 1 : 0, Math.abs(n.x) < 0.9 ? 0 : 1, 0).cross(n).normalize();
      const t2 = n.clone().cross(t1);
      const outer = Math.max(patch.aim.radius, 0.012 * size);
      for (const r of [outer, 0.8 * outer]) {
        const ring = [];
        for (let k = 0; k <= 48; k++) {
          const a = (2 * Math.PI * k) / 48;
          const q = at.clone().addScaledVector(t1, r * Math.cos(a)).addScaledVector(t2, r * Math.sin(a));
          ring.push(q.x, q.y, q.z);
        }
        const g = new THREE.BufferGeometry();
        g.setAttribute("position", new THREE.Float32BufferAttribute(ring, 3));
        scene.add(new THREE.Line(g, new THREE.LineBasicMaterial({ color: patch.colour })));
      }
    }
  }

  if (box.isEmpty()) box.set(new THREE.Vector3(-0.5, -0.5, -0.5), new THREE.Vector3(0.5, 0.5, 0.5));
  const centre = box.getCenter(new THREE.Vector3());
  const radius = Math.max(box.getSize(new THREE.Vector3()).length() / 2, 1e-9);

  const controls = new THREE.OrbitControls(camera, canvas);
  controls.target.copy(centre);
  controls.zoomToCursor = false;

  // The views of the SVG: front from -y, side from +x, top from +z (y up on the screen, nudged
  // off the pole so that the camera keeps z as its up), and the first, isometric, one.
  const directions = {
    reset: [1, -1, 1],
    front: [0, -1, 0],
    side: [1, 0, 0],
    top: [0, -1e-4, 1],
  };
  function show(name) {
    const d = new THREE.Vector3(...directions[name]).normalize();
    const fit = radius / Math.sin((camera.fov * Math.PI) / 360);
    camera.position.copy(centre).addScaledVector(d, 1.08 * fit);
    controls.target.copy(centre);
    camera.up.set(0, 0, 1);
    camera.lookAt(centre);
    controls.update();
    render();
    document.body.dataset.view = name;
  }

  function resize() {
    const w = Math.max(stage.clientWidth, 1);
    const h = Math.max(stage.clientHeight, 1);
    renderer.setSize(w, h, false);
    camera.aspect = w / h;
    // A wide stage fits the object by its height; a tall one by its width.
    camera.fov = w >= h ? 30 : (2 * Math.atan(Math.tan((15 * Math.PI) / 180) * (h / w)) * 180) / Math.PI;
    camera.updateProjectionMatrix();
  }

  const scratch = new THREE.Vector3();
  function render() {
    renderer.render(scene, camera);
    const w = canvas.clientWidth;
    const h = canvas.clientHeight;
    for (const { tag, point, normal, at } of tags) {
      // A contact on a face turned away from the viewer (its inward normal points away from the
      // camera's side) is behind its body: its label is faint, as the SVG draws such a dot hollow.
      const away = scratch.copy(camera.position).sub(point).dot(normal) > 0;
      tag.style.opacity = away ? "0.4" : "1";
      scratch.copy(at).project(camera);
      const visible = scratch.z < 1 && Math.abs(scratch.x) <= 1.05 && Math.abs(scratch.y) <= 1.05;
      tag.style.display = visible ? "" : "none";
      tag.style.left = `${((scratch.x + 1) / 2) * w}px`;
      tag.style.top = `${((1 - scratch.y) / 2) * h}px`;
    }
  }

  controls.addEventListener("change", render);
  for (const button of document.querySelectorAll("#tools button")) {
    button.addEventListener("click", () => show(button.dataset.view));
  }
  window.addEventListener("resize", () => {
    resize();
    render();
  });
  resize();
  show("reset");
  document.body.dataset.state = "ready";
})();
