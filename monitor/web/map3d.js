// murmur monitor dashboard, the 3D view: the team's surface components as ellipsoids
// (/api/ellipsoids; 1 or 2 sigma, coloured by height or by owner, the largest left out on
// request), the robots, their trails and the views of every library, in the world frame (z up),
// with orbit controls. three.js and its OrbitControls come from Debian's libjs-three
// (/scripts/three.js, /scripts/orbit-controls.js).
'use strict';

const Map3d = (() => {
  const CHUNK = 4096;           // ellipsoids per instanced mesh; a full one gets a successor
  const BACKGROUND = 0xf4f4f4;
  const BANDS = 10;             // height colours, blue (the box's floor) to red (its top)
  let renderer = null, scene = null, camera = null, controls = null;
  let unitSphere = null, viewCone = null, boxLines = null;
  let status = 'not started';
  // What to draw: sigma (the rows are at 2 sigma), the largest semi-axis drawn at that sigma
  // (metres; Infinity = all), colour 'height' or 'owner'.
  const options = { sigma: 1, maxAxisM: Infinity, colour: 'height' };
  const rows = [];              // every ellipsoid received, for redrawing with other options
  const buckets = new Map();    // colour key -> {material, meshes: [InstancedMesh]}
  let drawn = 0, hidden = 0;
  let zRange = [0, 1];
  let dynamic = null;           // robots, trails and views: rebuilt with every state
  let framed = false;

  function colourOf(robot) { return new THREE.Color().setHSL(((robot * 137) % 360) / 360, 0.7, 0.45); }
  function bandColour(band) { return new THREE.Color().setHSL((2 / 3) * (1 - band / (BANDS - 1)), 0.75, 0.5); }

  function init(canvas, initial) {
    Object.assign(options, initial || {});
    if (typeof THREE === 'undefined' || typeof THREE.OrbitControls === 'undefined') { status = 'no three.js'; return false; }
    try {
      renderer = new THREE.WebGLRenderer({ canvas, antialias: true, preserveDrawingBuffer: true });
    } catch (err) {
      status = 'no WebGL';
      return false;
    }
    renderer.setClearColor(BACKGROUND, 1);
    scene = new THREE.Scene();
    camera = new THREE.PerspectiveCamera(45, canvas.clientWidth / Math.max(1, canvas.clientHeight), 0.1, 10000);
    camera.up.set(0, 0, 1);  // the world frame's z is up; OrbitControls orbits about camera.up
    controls = new THREE.OrbitControls(camera, canvas);
    controls.addEventListener('change', render);
    scene.add(new THREE.AmbientLight(0xffffff, 0.55));
    const sun = new THREE.DirectionalLight(0xffffff, 0.65);
    sun.position.set(0.4, -0.6, 1.0);
    scene.add(sun);
    unitSphere = new THREE.SphereBufferGeometry(1, 12, 8);
    viewCone = new THREE.ConeBufferGeometry(0.5, 1.5, 8);
    viewCone.rotateZ(-Math.PI / 2);  // the cone's +y axis onto +x: a view looks along its yaw
    status = 'yes';
    return true;
  }

  function colourKey(e) {
    if (options.colour === 'owner') return 'r' + e[0];
    const t = (e[3] - zRange[0]) / Math.max(1e-6, zRange[1] - zRange[0]);
    return 'h' + Math.min(BANDS - 1, Math.max(0, Math.floor(t * BANDS)));
  }

  function meshFor(key) {
    let b = buckets.get(key);
    if (!b) {
      const colour = key[0] === 'r' ? colourOf(+key.slice(1)) : bandColour(+key.slice(1));
      b = { material: new THREE.MeshLambertMaterial({ color: colour }), meshes: [] };
      buckets.set(key, b);
    }
    let last = b.meshes[b.meshes.length - 1];
    if (!last || last.count >= CHUNK) {
      // Its own copy of the sphere: three.js r111 binds the instance matrices per geometry, so
      // two instanced meshes sharing one draw each other's instances.
      last = new THREE.InstancedMesh(unitSphere.clone(), b.material, CHUNK);
      last.count = 0;
      last.frustumCulled = false;  // its bounds are the unit sphere's, not the instances'
      b.meshes.push(last);
      scene.add(last);
    }
    return last;
  }

  // Instances the rows that pass the options; counts the rest as hidden.
  function draw(list) {
    const m = new THREE.Matrix4(), p = new THREE.Vector3(), q = new THREE.Quaternion(), s = new THREE.Vector3();
    const touched = new Set();
    const k = options.sigma / 2;
    for (const e of list) {
      if (k * e[6] > options.maxAxisM) { ++hidden; continue; }  // e[6]: the largest semi-axis
      const mesh = meshFor(colourKey(e));
      p.set(e[1], e[2], e[3]);
      q.set(e[7], e[8], e[9], e[10]);
      s.set(Math.max(k * e[4], 0.01), Math.max(k * e[5], 0.01), Math.max(k * e[6], 0.01));
      m.compose(p, q, s);
      mesh.setMatrixAt(mesh.count, m);
      mesh.count += 1;
      touched.add(mesh);
      ++drawn;
    }
    for (const mesh of touched) mesh.instanceMatrix.needsUpdate = true;
  }

  // rows: [robot, x, y, z, a, b, c, qx, qy, qz, qw] at 2 sigma (semi-axes a <= b <= c along the
  // rotated x, y, z).
  function addEllipsoids(list) {
    for (const e of list) rows.push(e);
    if (renderer) draw(list);
  }

  // New options: every ellipsoid is drawn again.
  function setOptions(changes) {
    Object.assign(options, changes);
    if (!renderer) return;
    for (const b of buckets.values()) {
      for (const mesh of b.meshes) { scene.remove(mesh); mesh.geometry.dispose(); }
      b.material.dispose();
    }
    buckets.clear();
    drawn = 0; hidden = 0;
    draw(rows);
    render();
  }

  function disposeDynamic() {
    if (!dynamic) return;
    scene.remove(dynamic);
    dynamic.traverse(o => { if (o.geometry && o.geometry !== viewCone && o.geometry !== unitSphere) o.geometry.dispose(); if (o.material) o.material.dispose(); });
    dynamic = null;
  }

  function frame(lo, hi) {
    const centre = new THREE.Vector3((lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2, (lo[2] + hi[2]) / 2);
    const span = Math.max(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2], 1);
    controls.target.copy(centre);
    camera.position.set(centre.x - 0.15 * span, centre.y - 0.75 * span, centre.z + 0.7 * span);
    camera.near = span / 1000; camera.far = span * 20;
    camera.updateProjectionMatrix();
    controls.update();
    const size = new THREE.Vector3(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]);
    boxLines = new THREE.LineSegments(new THREE.EdgesGeometry(new THREE.BoxBufferGeometry(size.x, size.y, size.z)),
                                      new THREE.LineBasicMaterial({ color: 0x000000 }));
    boxLines.position.copy(centre);
    scene.add(boxLines);
    framed = true;
    zRange = [lo[2], hi[2]];
    if (rows.length > 0) setOptions({});  // rows drawn before the box was known: colour them by its heights
  }

  // Robots (spheres), trails (lines) and views (cones along their yaw) of one state; returns
  // the number of robot markers drawn.
  function update(state) {
    if (!renderer) return 0;
    const lo = state.world_box.min_W, hi = state.world_box.max_W;
    if (!framed) frame(lo, hi);
    disposeDynamic();
    dynamic = new THREE.Group();
    const span = Math.max(hi[0] - lo[0], hi[1] - lo[1], 1);
    const marker = Math.max(0.3, span / 120);
    let markers = 0;
    for (const r of state.robots) {
      const colour = colourOf(r.robot);
      if (r.trail.length > 1) {
        const points = new Float32Array(3 * r.trail.length);
        r.trail.forEach((t, i) => { points[3 * i] = t[0]; points[3 * i + 1] = t[1]; points[3 * i + 2] = t.length > 2 ? t[2] : 0; });
        const g = new THREE.BufferGeometry();
        g.setAttribute('position', new THREE.BufferAttribute(points, 3));
        dynamic.add(new THREE.Line(g, new THREE.LineBasicMaterial({ color: colour })));
      }
      if (!r.p_W) continue;
      const body = new THREE.Mesh(unitSphere, new THREE.MeshBasicMaterial({ color: colour }));
      body.position.set(r.p_W[0], r.p_W[1], r.p_W[2]);
      body.scale.setScalar(marker);
      dynamic.add(body);
      ++markers;
    }
    const views = state.views || [];
    if (views.length > 0) {
      const mesh = new THREE.InstancedMesh(viewCone, new THREE.MeshLambertMaterial({ color: 0x555555 }), views.length);
      mesh.frustumCulled = false;
      const m = new THREE.Matrix4(), q = new THREE.Quaternion(), axis = new THREE.Vector3(0, 0, 1);
      views.forEach((v, i) => {
        q.setFromAxisAngle(axis, v[3]);
        m.compose(new THREE.Vector3(v[1], v[2], v.length > 5 ? v[5] : 0), q, new THREE.Vector3(marker, marker, marker));
        mesh.setMatrixAt(i, m);
      });
      dynamic.add(mesh);
    }
    scene.add(dynamic);
    render();
    return markers;
  }

  function render() {
    if (!renderer) return;
    const canvas = renderer.domElement;
    const w = canvas.clientWidth, h = canvas.clientHeight;
    if (w > 0 && h > 0 && (canvas.width !== w || canvas.height !== h)) {
      renderer.setSize(w, h, false);
      camera.aspect = w / h;
      camera.updateProjectionMatrix();
    }
    renderer.render(scene, camera);
  }

  return { init, addEllipsoids, setOptions, update, status: () => status, drawn: () => drawn, hidden: () => hidden,
           options: () => Object.assign({}, options) };
})();
