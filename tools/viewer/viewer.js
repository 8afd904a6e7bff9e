// viewer.js: the replay viewer's script: loads and checks a fw-replay file (README.md), builds the
// robot, terrain and overlays with three.js (Debian's libjs-three, r111) and plays the run; with
// ?mode=strip it renders a strip of snapshots instead (tools/viewer/snapshots.py; &overlays=0:
// robot and terrain alone; &robot=0: terrain alone).
'use strict';

(function () {
  // What the page reports to scripts (tools/viewer/headless.py reads it).
  const status = (window.fwViewer = { state: 'starting', error: null, frames: 0, panels: [], bench: null });
  const params = new URLSearchParams(window.location.search);
  const messageBox = document.getElementById('message');

  function fail(text) {
    status.state = 'error';
    status.error = text;
    messageBox.textContent = 'Cannot show this replay:\n' + text;
    messageBox.style.display = 'block';
    document.getElementById('intro').style.display = 'none';
    console.warn('fw viewer: ' + text);
  }

  if (typeof THREE === 'undefined') {
    fail('three.js did not load (three.min.js next to index.html: run make viewer, which copies it from ' +
         '/usr/share/javascript/three/, Debian package libjs-three)');
    return;
  }
  THREE.Object3D.DefaultUp.set(0, 0, 1);  // the replay's world is z-up

  // ---- checking a replay file ----------------------------------------------------------------
  const SHAPES = ['box', 'sphere', 'capsule', 'cylinder'];

  function isNumbers(a, n) {
    return Array.isArray(a) && a.length === n && a.every((v) => typeof v === 'number' && isFinite(v));
  }

  // Returns null when d is a usable replay, else a message naming the key and the frame.
  function checkReplay(d) {
    if (d === null || typeof d !== 'object' || Array.isArray(d)) return 'the file is not a JSON object';
    if (d.format !== 'fw-replay') return "not a fw-replay file: its 'format' is " + JSON.stringify(d.format) + ", expected \"fw-replay\"";
    if (d.version !== 1) return 'replay version ' + JSON.stringify(d.version) + ' is not supported (this page reads version 1)';
    if (!Array.isArray(d.links) || d.links.length === 0) return "'links' is missing or empty";
    for (let i = 0; i < d.links.length; ++i) {
      const l = d.links[i];
      if (typeof l.name !== 'string' || !Array.isArray(l.shapes)) return 'link ' + i + ": needs 'name' and 'shapes'";
      for (const s of l.shapes) {
        if (!SHAPES.includes(s.type)) return 'link ' + l.name + ': unknown shape type ' + JSON.stringify(s.type);
        if (!isNumbers(s.pos, 3) || !isNumbers(s.quat, 4)) return 'link ' + l.name + ": a shape needs 'pos' [3] and 'quat' [4]";
        if (s.type === 'box' ? !isNumbers(s.size, 3) : !(s.radius > 0 && s.length >= 0)) {
          return 'link ' + l.name + ': a ' + s.type + ' shape has no valid size';
        }
      }
    }
    if (!Array.isArray(d.terrain)) return "'terrain' is missing";
    let moving = 0;
    for (let i = 0; i < d.terrain.length; ++i) {
      const p = d.terrain[i];
      if (p.type === 'plane') continue;
      if (p.type !== 'box' || !isNumbers(p.size, 3) || !isNumbers(p.pos, 3) || !isNumbers(p.quat, 4)) {
        return 'terrain ' + i + ": expected a plane or a box with 'size', 'pos', 'quat'";
      }
      if (p.moving) ++moving;
    }
    if (!Array.isArray(d.phases)) return "'phases' is missing (the file may be cut short)";
    if (!Array.isArray(d.frames) || d.frames.length === 0) return "'frames' is missing or empty";
    const n = 7 * d.links.length;
    let last = -Infinity;
    for (let i = 0; i < d.frames.length; ++i) {
      const f = d.frames[i];
      const at = 'frame ' + i + ': ';
      if (typeof f !== 'object' || f === null) return at + 'not an object';
      if (typeof f.t !== 'number' || !(f.t > last)) return at + "'t' is missing or not increasing";
      last = f.t;
      if (!isNumbers(f.links, n)) {
        return at + "'links' must hold " + n + ' finite numbers (' + d.links.length + ' links x 7), it has ' +
               (Array.isArray(f.links) ? f.links.length : 'none');
      }
      if (!isNumbers(f.com, 3) || !isNumbers(f.com_ground, 3)) return at + "'com' and 'com_ground' need 3 numbers";
      if (f.cop !== null && !isNumbers(f.cop, 3)) return at + "'cop' must be null or 3 numbers";
      if (!Array.isArray(f.forces) || !f.forces.every((x) => isNumbers(x, 6))) return at + "'forces' must be [[px,py,pz,fx,fy,fz], ...]";
      if (f.step !== undefined && !isNumbers(f.step, 4)) return at + "'step' must be [x, y, z, yaw]";
      if (f.pushes !== undefined && !(Array.isArray(f.pushes) && f.pushes.every((x) => isNumbers(x, 6)))) {
        return at + "'pushes' must be [[px,py,pz,fx,fy,fz], ...]";
      }
      if (moving > 0 && !isNumbers(f.blocks, 7 * moving)) return at + "'blocks' must hold 7 numbers per moving terrain box";
      if (!Number.isInteger(f.phase) || f.phase < 0 || f.phase >= d.phases.length) return at + "'phase' is not an index into 'phases'";
    }
    return null;
  }

  // ---- scene ---------------------------------------------------------------------------------
  const view = document.getElementById('view');
  // ?antialias=0 draws without multisampling (faster with a software renderer).
  const renderer = new THREE.WebGLRenderer({ antialias: params.get('antialias') !== '0', preserveDrawingBuffer: true });
  renderer.setPixelRatio(1);
  view.appendChild(renderer.domElement);
  const scene = new THREE.Scene();
  scene.background = new THREE.Color(0xeef2f6);
  scene.add(new THREE.HemisphereLight(0xffffff, 0x888880, 0.75));
  const sun = new THREE.DirectionalLight(0xffffff, 0.6);
  sun.position.set(2, -3, 5);
  scene.add(sun);
  const camera = new THREE.PerspectiveCamera(35, 1, 0.05, 200);
  // Side view from -y, a little ahead and above (thesis Fig. 4.1(a) shows the robot from the side).
  const cameraOffset = new THREE.Vector3(0.2, -3.7, 0.3);
  const controls = new THREE.OrbitControls(camera, renderer.domElement);

  const robotMaterial = new THREE.MeshLambertMaterial({ color: 0x8aa0b8 });
  const footMaterial = new THREE.MeshLambertMaterial({ color: 0x4f5d6e });
  const terrainMaterial = new THREE.MeshLambertMaterial({ color: 0xc9b89a });
  const blockMaterial = new THREE.MeshLambertMaterial({ color: 0xa0783c });

  function setPose(obj, a, k) {  // a[k..k+6] = x y z qw qx qy qz
    obj.position.set(a[k], a[k + 1], a[k + 2]);
    obj.quaternion.set(a[k + 4], a[k + 5], a[k + 6], a[k + 3]);
  }

  function shapeMesh(s, material) {
    const g = new THREE.Group();
    setPose(g, s.pos.concat(s.quat), 0);
    const alongZ = (mesh) => { mesh.rotation.x = Math.PI / 2; return mesh; };  // three's cylinders run along y
    if (s.type === 'box') {
      g.add(new THREE.Mesh(new THREE.BoxBufferGeometry(s.size[0], s.size[1], s.size[2]), material));
    } else if (s.type === 'sphere') {
      g.add(new THREE.Mesh(new THREE.SphereBufferGeometry(s.radius, 20, 14), material));
    } else {
      g.add(alongZ(new THREE.Mesh(new THREE.CylinderBufferGeometry(s.radius, s.radius, s.length, 20), material)));
      if (s.type === 'capsule') {
        for (const z of [-0.5 * s.length, 0.5 * s.length]) {
          const cap = new THREE.Mesh(new THREE.SphereBufferGeometry(s.radius, 20, 14), material);
          cap.position.z = z;
          g.add(cap);
        }
      }
    }
    return g;
  }

  // A solid arrow (three's ArrowHelper draws a 1 pixel line) along +z of its group, unit length;
  // setArrow places it from `from` along `vec` with length `len`.
  function solidArrow(color) {
    const material = new THREE.MeshLambertMaterial({ color: color });
    const g = new THREE.Group();
    const shaft = new THREE.Mesh(new THREE.CylinderBufferGeometry(0.012, 0.012, 1, 10), material);
    const head = new THREE.Mesh(new THREE.ConeBufferGeometry(0.035, 0.09, 14), material);
    shaft.rotation.x = head.rotation.x = Math.PI / 2;
    g.add(shaft, head);
    g.userData = { shaft: shaft, head: head };
    return g;
  }
  const zAxis = new THREE.Vector3(0, 0, 1);
  function setArrow(a, from, dir, len) {
    const shaftLen = Math.max(0.01, len - 0.09);
    a.position.copy(from);
    a.quaternion.setFromUnitVectors(zAxis, dir);
    a.userData.shaft.scale.set(1, shaftLen, 1);  // the cylinder's length runs along its y
    a.userData.shaft.position.z = 0.5 * shaftLen;
    a.userData.head.position.z = shaftLen + 0.045;
  }

  function disc(radius, color) {
    const m = new THREE.Mesh(new THREE.CircleBufferGeometry(radius, 24), new THREE.MeshBasicMaterial({ color: color }));
    return m;
  }

  function footprint(color) {  // a sole-sized outline, 0.26 m x 0.14 m, in its own xy plane
    const pts = [[0.13, 0.07], [-0.13, 0.07], [-0.13, -0.07], [0.13, -0.07]].map((p) => new THREE.Vector3(p[0], p[1], 0.004));
    return new THREE.LineLoop(new THREE.BufferGeometry().setFromPoints(pts), new THREE.LineBasicMaterial({ color: color }));
  }

  let replay = null, robotGroup = null;
  let linkObjects = [], blockObjects = [], forceArrows = [], pushArrows = [], stepTrail = [];
  const overlays = { forces: new THREE.Group(), com: new THREE.Group(), steps: new THREE.Group() };
  const comBall = new THREE.Mesh(new THREE.SphereBufferGeometry(0.035, 16, 12), new THREE.MeshBasicMaterial({ color: 0xd62728 }));
  const comGround = disc(0.035, 0xd62728);
  const comLineGeometry = new THREE.BufferGeometry().setFromPoints([new THREE.Vector3(), new THREE.Vector3()]);
  const comLine = new THREE.Line(comLineGeometry, new THREE.LineBasicMaterial({ color: 0xd62728 }));
  const copDisc = disc(0.028, 0x2ca02c);
  overlays.com.add(comBall, comGround, comLine, copDisc);
  for (const m of overlays.com.children) {  // drawn over the robot: the CoM is inside it, the CoP under a sole
    m.material.depthTest = false;
    m.renderOrder = 10;
  }
  const stepTarget = footprint(0xff7f0e);
  overlays.steps.add(stepTarget);

  function build(d) {
    replay = d;
    const robot = (robotGroup = new THREE.Group());
    linkObjects = d.links.map((l) => {
      const g = new THREE.Group();
      const material = /foot|sole/.test(l.name) ? footMaterial : robotMaterial;
      for (const s of l.shapes) g.add(shapeMesh(s, material));
      robot.add(g);
      return g;
    });
    scene.add(robot);
    blockObjects = [];
    for (const p of d.terrain) {
      if (p.type === 'plane') {
        const ground = new THREE.Mesh(new THREE.PlaneBufferGeometry(80, 80), new THREE.MeshLambertMaterial({ color: 0xb9b3a4 }));
        scene.add(ground);
        const grid = new THREE.GridHelper(80, 160, 0xa8a498, 0xbdb9ad);
        grid.rotation.x = Math.PI / 2;  // GridHelper lies in xz
        grid.position.z = 0.001;
        scene.add(grid);
        continue;
      }
      const box = shapeMesh({ type: 'box', size: p.size, pos: p.pos, quat: p.quat }, p.moving ? blockMaterial : terrainMaterial);
      scene.add(box);
      if (p.moving) blockObjects.push(box);
    }
    forceArrows = [];
    const nFeet = d.frames[0].forces.length;
    for (let i = 0; i < nFeet; ++i) {
      const a = solidArrow(0x1f77b4);
      forceArrows.push(a);
      overlays.forces.add(a);
    }
    // Every distinct footstep target, with the time it first appears.
    stepTrail = [];
    let lastKey = '';
    for (const f of d.frames) {
      if (!f.step) continue;
      const key = f.step.join(',');
      if (key === lastKey) continue;
      lastKey = key;
      const fp = footprint(0xbbbbbb);
      fp.position.set(f.step[0], f.step[1], f.step[2]);
      fp.rotation.z = f.step[3];
      fp.userData.t = f.t;
      stepTrail.push(fp);
      overlays.steps.add(fp);
    }
    scene.add(overlays.forces, overlays.com, overlays.steps);
    status.frames = d.frames.length;
  }

  function frameIndexAt(t) {  // last frame with frame.t <= t
    const fr = replay.frames;
    let lo = 0, hi = fr.length - 1;
    if (t <= fr[0].t) return 0;
    while (lo < hi) {
      const mid = (lo + hi + 1) >> 1;
      if (fr[mid].t <= t) lo = mid; else hi = mid - 1;
    }
    return lo;
  }

  const FORCE_SCALE_M_PER_N = 1 / 1000;  // arrow length: 1 m per 1000 N
  function showFrame(i) {
    const f = replay.frames[i];
    for (let l = 0; l < linkObjects.length; ++l) setPose(linkObjects[l], f.links, 7 * l);
    for (let b = 0; b < blockObjects.length; ++b) setPose(blockObjects[b], f.blocks, 7 * b);
    f.forces.forEach((p, k) => {
      const force = new THREE.Vector3(p[3], p[4], p[5]);
      const n = force.length();
      forceArrows[k].visible = n > 5;
      if (n > 5) setArrow(forceArrows[k], new THREE.Vector3(p[0], p[1], p[2]), force.divideScalar(n), Math.max(0.1, n * FORCE_SCALE_M_PER_N));
    });
    const pushes = f.pushes || [];
    while (pushArrows.length < pushes.length) {
      pushArrows.push(solidArrow(0xe6550d));
      overlays.forces.add(pushArrows[pushArrows.length - 1]);
    }
    pushArrows.forEach((a, k) => {
      a.visible = k < pushes.length;
      if (!a.visible) return;
      const p = pushes[k], force = new THREE.Vector3(p[3], p[4], p[5]);
      const len = Math.max(0.1, force.length() * FORCE_SCALE_M_PER_N), dir = force.normalize();
      // the arrow ends at the pushed link
      setArrow(a, new THREE.Vector3(p[0], p[1], p[2]).addScaledVector(dir, -len), dir, len);
    });
    comBall.position.fromArray(f.com);
    comGround.position.set(f.com_ground[0], f.com_ground[1], f.com_ground[2] + 0.003);
    comLineGeometry.setFromPoints([comBall.position, comGround.position]);
    copDisc.visible = f.cop !== null;
    if (f.cop) copDisc.position.set(f.cop[0], f.cop[1], f.cop[2] + 0.005);
    stepTarget.visible = !!f.step;
    if (f.step) {
      stepTarget.position.set(f.step[0], f.step[1], f.step[2] + 0.002);
      stepTarget.rotation.z = f.step[3];
    }
    for (const fp of stepTrail) fp.visible = fp.userData.t <= f.t;
  }

  function pelvisPosition(i) {  // the root link (first in the file) at frame i
    const a = replay.frames[i].links;
    return new THREE.Vector3(a[0], a[1], a[2]);
  }

  function aimCamera(i) {
    const p = pelvisPosition(i);
    const target = new THREE.Vector3(p.x, p.y, p.z - 0.05);
    camera.position.copy(target).add(cameraOffset);
    camera.lookAt(target);
    controls.target.copy(target);
  }

  // ---- strip mode: N snapshots side by side ----------------------------------------------------
  function renderStrip() {
    document.body.classList.add('strip');
    const d = replay;
    const t0 = d.frames[0].t, t1 = d.frames[d.frames.length - 1].t;
    let times;
    if (params.get('times')) {
      times = params.get('times').split(',').map(Number);
      if (!times.every(isFinite)) return fail("'times' in the address must be numbers separated by commas");
    } else {
      const n = Math.max(1, Math.min(24, parseInt(params.get('n') || '6', 10) || 6));
      times = Array.from({ length: n }, (_, k) => (n === 1 ? t0 : t0 + (k * (t1 - t0)) / (n - 1)));
    }
    const pw = parseInt(params.get('panel_w') || '300', 10), ph = parseInt(params.get('panel_h') || '420', 10);
    const labelH = 26;
    renderer.setSize(pw * times.length, ph);
    renderer.domElement.style.marginTop = labelH + 'px';
    renderer.autoClear = false;
    renderer.setScissorTest(true);
    renderer.setClearColor(scene.background);
    renderer.clear();
    if (params.get('overlays') === '0') {  // the robot and the terrain alone
      for (const k in overlays) overlays[k].visible = false;
    }
    if (params.get('robot') === '0') robotGroup.visible = false;  // the terrain alone (the page test's reference)
    camera.aspect = pw / ph;
    camera.updateProjectionMatrix();
    status.panels = [];
    times.forEach((t, k) => {
      const i = frameIndexAt(t);
      showFrame(i);
      aimCamera(i);
      camera.updateMatrixWorld();
      renderer.setViewport(k * pw, 0, pw, ph);
      renderer.setScissor(k * pw, 0, pw, ph);
      renderer.render(scene, camera);
      const ndc = pelvisPosition(i).project(camera);
      status.panels.push({ t: d.frames[i].t, pelvis_px: [k * pw + ((ndc.x + 1) / 2) * pw, labelH + ((1 - ndc.y) / 2) * ph] });
      const label = document.createElement('div');
      label.className = 'label';
      label.style.left = k * pw + 'px';
      label.style.top = '4px';
      label.style.width = pw + 'px';
      label.textContent = 't = ' + d.frames[i].t.toFixed(2) + ' s';
      document.body.appendChild(label);
    });
    status.width = pw * times.length;
    status.height = ph + labelH;
    status.state = 'ready';
  }

  // ---- interactive mode ----------------------------------------------------------------------
  const ui = {
    play: document.getElementById('play'), speed: document.getElementById('speed'), slider: document.getElementById('slider'),
    clock: document.getElementById('clock'), forces: document.getElementById('show_forces'),
    com: document.getElementById('show_com'), steps: document.getElementById('show_steps'), follow: document.getElementById('follow'),
  };
  let playing = false, tNow = 0, current = 0, lastWall = null;

  function resize() {
    const w = view.clientWidth, h = view.clientHeight;
    renderer.setSize(w, h);
    camera.aspect = w / Math.max(1, h);
    camera.updateProjectionMatrix();
  }

  function setFrame(i) {
    const before = pelvisPosition(current);
    current = i;
    showFrame(i);
    if (ui.follow.checked) {  // move camera and orbit centre with the pelvis (ground plane only)
      const delta = pelvisPosition(i).sub(before);
      delta.z = 0;
      camera.position.add(delta);
      controls.target.add(delta);
    }
    ui.slider.value = String(i);
    const f = replay.frames[i];
    const end = replay.frames[replay.frames.length - 1].t;
    ui.clock.textContent = 't = ' + f.t.toFixed(3) + ' / ' + end.toFixed(3) + ' s   ' + replay.phases[f.phase];
  }

  function togglePlay() {
    if (!replay) return;
    playing = !playing;
    if (playing && current === replay.frames.length - 1) tNow = replay.frames[0].t;
    ui.play.textContent = playing ? 'Pause' : 'Play';
    lastWall = null;
  }

  function tick() {
    const wallMs = performance.now();
    if (playing && replay) {
      if (lastWall !== null) tNow += ((wallMs - lastWall) / 1000) * parseFloat(ui.speed.value);
      lastWall = wallMs;
      const end = replay.frames[replay.frames.length - 1].t;
      if (tNow >= end) { tNow = end; togglePlay(); }
      setFrame(frameIndexAt(tNow));
    }
    overlays.forces.visible = ui.forces.checked;
    overlays.com.visible = ui.com.checked;
    overlays.steps.visible = ui.steps.checked;
    controls.update();
    renderer.render(scene, camera);
    if (status.bench) status.bench.frames += 1;
    requestAnimationFrame(tick);
  }

  function startInteractive() {
    document.getElementById('intro').style.display = 'none';
    resize();
    window.addEventListener('resize', resize);
    ui.slider.max = String(replay.frames.length - 1);
    aimCamera(0);
    setFrame(0);
    renderer.render(scene, camera);
    status.state = 'ready';
    const benchSeconds = parseFloat(params.get('bench') || '0');
    if (benchSeconds > 0) {  // play at 1x for benchSeconds and count the frames drawn
      const start = performance.now(), t0 = replay.frames[0].t;
      status.bench = { frames: 0 };
      togglePlay();
      setTimeout(() => {
        const wall = (performance.now() - start) / 1000;
        status.bench = { frames: status.bench.frames, wall_s: wall, fps: status.bench.frames / wall,
                         replay_s: tNow - t0, done: true };
      }, benchSeconds * 1000);
    }
    requestAnimationFrame(tick);
  }

  ui.play.addEventListener('click', togglePlay);
  ui.slider.addEventListener('input', () => {
    if (!replay) return;
    setFrame(parseInt(ui.slider.value, 10));
    tNow = replay.frames[current].t;
  });
  window.addEventListener('keydown', (e) => { if (e.code === 'Space' && e.target.tagName !== 'INPUT') { e.preventDefault(); togglePlay(); } });

  // ---- loading -------------------------------------------------------------------------------
  function loadText(name, text) {
    if (replay) { window.location.reload(); return; }  // one replay per page: a new file starts afresh
    let d;
    try {
      d = JSON.parse(text);
    } catch (e) {
      return fail(name + ' is not JSON (' + e.message + ')');
    }
    const problem = checkReplay(d);
    if (problem) return fail(name + ': ' + problem);
    build(d);
    if (params.get('mode') === 'strip') renderStrip(); else startInteractive();
  }

  function loadFile(file) {
    const reader = new FileReader();
    reader.onload = () => loadText(file.name, reader.result);
    reader.onerror = () => fail('cannot read ' + file.name);
    reader.readAsText(file);
  }
  document.getElementById('file').addEventListener('change', (e) => { if (e.target.files[0]) loadFile(e.target.files[0]); });
  window.addEventListener('dragover', (e) => e.preventDefault());
  window.addEventListener('drop', (e) => { e.preventDefault(); if (e.dataTransfer.files[0]) loadFile(e.dataTransfer.files[0]); });

  const url = params.get('replay');
  if (url) {
    status.state = 'loading';
    fetch(url)
      .then((r) => (r.ok ? r.text() : Promise.reject(new Error('HTTP ' + r.status))))
      .then(
        // outside the promise chain, so that a fault in the page itself is an uncaught error
        (text) => setTimeout(() => loadText(url, text), 0),
        (e) => fail('cannot read ' + url + ' (' + e.message + '; from a file:// page a browser may refuse to ' +
                    'read files: use the file button, or serve the folder with python3 -m http.server)'));
  } else {
    status.state = 'waiting';
    document.getElementById('intro').style.display = 'block';
    resize();
    renderer.render(scene, camera);
  }
})();
