// upanel report: interactive 3-D view of the run's snapshots (three.js from Debian libjs-three).
// Positions, faces and colour indices arrive as base64 Float32/Int32/Uint8 arrays computed by
// the report code; this script only turns panels into triangles and steps between snapshots.
(function () {
  'use strict';

  var container = document.getElementById('view3d-canvas');
  var source = document.getElementById('view3d-data');
  if (!container || !source || typeof THREE === 'undefined') return;
  var scene3d = JSON.parse(source.textContent);

  function bytes(text) {
    var raw = atob(text);
    var out = new Uint8Array(raw.length);
    for (var i = 0; i < raw.length; i++) out[i] = raw.charCodeAt(i);
    return out;
  }
  function floats(text) { return new Float32Array(bytes(text).buffer); }
  function ints(text) { return new Int32Array(bytes(text).buffer); }

  var renderer;
  try {
    renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
  } catch (error) {
    container.innerHTML = '<p class="no-plot">The 3-D view needs WebGL, which this browser does not offer.</p>';
    return;
  }
  container.innerHTML = '';
  renderer.setPixelRatio(window.devicePixelRatio || 1);
  renderer.setClearColor(0xffffff, 1);
  container.appendChild(renderer.domElement);

  var scene = new THREE.Scene();
  scene.add(new THREE.AmbientLight(0xffffff, 0.55));
  var key = new THREE.DirectionalLight(0xffffff, 0.6);
  scene.add(key);

  var palette = bytes(scene3d.palette);
  var meshes = scene3d.meshes.map(function (m) { return ints(m.faces); });
  var bodyMaterial = new THREE.MeshLambertMaterial({
    vertexColors: THREE.VertexColors, side: THREE.DoubleSide,
    polygonOffset: true, polygonOffsetFactor: 1, polygonOffsetUnits: 1
  });
  var edgeMaterial = new THREE.LineBasicMaterial({ color: 0x26303d, transparent: true, opacity: 0.22 });
  var wakeMaterial = new THREE.MeshBasicMaterial({
    color: 0x7d93ab, transparent: true, opacity: 0.2, side: THREE.DoubleSide, depthWrite: false
  });

  /** Triangles of panels given as 4 vertex indices each (-1: a triangle), split along a-c. */
  function triangles(faces, visit) {
    for (var f = 0; f + 3 < faces.length; f += 4) {
      visit(f / 4, faces[f], faces[f + 1], faces[f + 2]);
      if (faces[f + 3] >= 0) visit(f / 4, faces[f], faces[f + 2], faces[f + 3]);
    }
  }

  /** The three.js objects of snapshot k, made the first time it is shown. */
  var built = [];
  function build(k) {
    if (built[k]) return built[k];
    var snap = scene3d.snapshots[k];
    var faces = meshes[snap.body.mesh];
    var vertices = floats(snap.body.positions);
    var colourIndex = bytes(snap.body.colours);
    var count = 0;
    triangles(faces, function () { count++; });
    var positions = new Float32Array(count * 9), colours = new Float32Array(count * 9), at = 0;
    triangles(faces, function (panel, a, b, c) {
      var colour = colourIndex[panel] * 3;
      [a, b, c].forEach(function (v) {
        for (var i = 0; i < 3; i++) {
          positions[at + i] = vertices[v * 3 + i];
          colours[at + i] = palette[colour + i] / 255;
        }
        at += 3;
      });
    });
    var bodyGeometry = new THREE.BufferGeometry();
    bodyGeometry.setAttribute('position', new THREE.BufferAttribute(positions, 3));
    bodyGeometry.setAttribute('color', new THREE.BufferAttribute(colours, 3));
    bodyGeometry.computeVertexNormals();
    var group = { body: new THREE.Mesh(bodyGeometry, bodyMaterial), edges: null, wake: null };
    if (scene3d.edges) {
      var pairs = [];
      for (var f = 0; f + 3 < faces.length; f += 4) {
        var n = faces[f + 3] >= 0 ? 4 : 3;
        for (var e = 0; e < n; e++) pairs.push(faces[f + e], faces[f + (e + 1) % n]);
      }
      var edgeGeometry = new THREE.BufferGeometry();
      edgeGeometry.setAttribute('position', new THREE.BufferAttribute(vertices, 3));
      edgeGeometry.setIndex(new THREE.BufferAttribute(new Uint32Array(pairs), 1));
      group.edges = new THREE.LineSegments(edgeGeometry, edgeMaterial);
    }
    if (snap.wake.panels > 0) {
      var wakeIndex = [];
      triangles(ints(snap.wake.faces), function (panel, a, b, c) { wakeIndex.push(a, b, c); });
      var wakeGeometry = new THREE.BufferGeometry();
      wakeGeometry.setAttribute('position', new THREE.BufferAttribute(floats(snap.wake.positions), 3));
      wakeGeometry.setIndex(new THREE.BufferAttribute(new Uint32Array(wakeIndex), 1));
      group.wake = new THREE.Mesh(wakeGeometry, wakeMaterial);
    }
    built[k] = group;
    return group;
  }

  var showWake = true, showEdges = true, current = -1;
  var slider = document.getElementById('view3d-step');
  var timeText = document.getElementById('view3d-time');
  var caption = document.getElementById('view3d-caption');
  var clipNote = document.getElementById('view3d-clip-note');

  function show(k) {
    k = Math.max(0, Math.min(scene3d.snapshots.length - 1, k));
    if (k === current) return;
    if (current >= 0) {
      var old = built[current];
      [old.body, old.edges, old.wake].forEach(function (o) { if (o) scene.remove(o); });
    }
    var group = build(k);
    scene.add(group.body);
    if (group.edges) { group.edges.visible = showEdges; scene.add(group.edges); }
    if (group.wake) { group.wake.visible = showWake; scene.add(group.wake); }
    current = k;
    var snap = scene3d.snapshots[k];
    if (slider) slider.value = String(k);
    if (timeText) timeText.textContent = snap.label;
    if (caption) caption.textContent = snap.caption + scene3d.hint;
    if (clipNote) {
      clipNote.textContent = snap.clip_note;
      clipNote.hidden = !snap.clip_note;
    }
    draw();
  }

  var centre = new THREE.Vector3(scene3d.centre[0], scene3d.centre[1], scene3d.centre[2]);
  var radius = scene3d.radius;
  var camera = new THREE.PerspectiveCamera(30, 1, radius / 100, radius * 2000);
  camera.up.set(0, 0, 1);  // solver frame: z up
  var controls = new THREE.OrbitControls(camera, renderer.domElement);
  controls.target.copy(centre);
  controls.enableDamping = false;
  controls.screenSpacePanning = true;

  var directions = {
    iso: scene3d.iso,
    top: [0, 0, 1],
    side: [0, -1, 0],
    front: [-1, 0, 0]
  };
  function view(name) {
    var d = directions[name] || directions.iso;
    var dir = new THREE.Vector3(d[0], d[1], d[2]).normalize();
    // The bounding sphere over-estimates flat bodies (wings): 0.85 of its framing distance fills the view.
    var distance = radius / Math.sin(THREE.Math.degToRad(camera.fov / 2)) * 0.85;
    camera.up.set(0, 0, 1);
    if (name === 'top') camera.up.set(1, 0, 0).negate();
    camera.position.copy(centre).addScaledVector(dir, distance);
    controls.target.copy(centre);
    camera.lookAt(centre);
    controls.update();
    draw();
  }

  function draw() {
    key.position.copy(camera.position).add(new THREE.Vector3(0, 0, radius * 2));
    renderer.render(scene, camera);
  }

  function resize() {
    var w = container.clientWidth, h = container.clientHeight;
    if (w === 0 || h === 0) return;
    renderer.setSize(w, h, false);
    camera.aspect = w / h;
    camera.updateProjectionMatrix();
    draw();
  }

  controls.addEventListener('change', draw);
  window.addEventListener('resize', resize);
  window.addEventListener('beforeprint', resize);
  var buttons = document.querySelectorAll('.view3d-toolbar button[data-view]');
  for (var b = 0; b < buttons.length; b++)
    buttons[b].addEventListener('click', function (event) { view(event.target.getAttribute('data-view')); });
  var toggles = document.querySelectorAll('.view3d-toolbar input[data-toggle]');
  for (var t = 0; t < toggles.length; t++) {
    toggles[t].addEventListener('change', function (event) {
      var wake = event.target.getAttribute('data-toggle') === 'wake';
      if (wake) showWake = event.target.checked; else showEdges = event.target.checked;
      var group = built[current];
      var target = group && (wake ? group.wake : group.edges);
      if (target) target.visible = event.target.checked;
      draw();
    });
  }

  var playing = null;
  var play = document.querySelector('.view3d-steps button[data-play]');
  function stop() {
    if (playing === null) return;
    clearInterval(playing);
    playing = null;
    if (play) play.textContent = 'Play';
  }
  if (slider) slider.addEventListener('input', function () { stop(); show(Number(slider.value)); });
  var steps = document.querySelectorAll('.view3d-steps button[data-step]');
  for (var s = 0; s < steps.length; s++)
    steps[s].addEventListener('click', function (event) {
      stop();
      show(current + Number(event.currentTarget.getAttribute('data-step')));
    });
  if (play) {
    play.addEventListener('click', function () {
      if (playing !== null) { stop(); return; }
      if (current === scene3d.snapshots.length - 1) show(0);
      play.textContent = 'Pause';
      playing = setInterval(function () {
        if (current >= scene3d.snapshots.length - 1) { stop(); return; }
        show(current + 1);
      }, 400);
    });
  }

  resize();
  show(scene3d.snapshots.length - 1);
  view('iso');
  window.upanelView3d = { show: show, current: function () { return current; }, count: scene3d.snapshots.length };
})();
