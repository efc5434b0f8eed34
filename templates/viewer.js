// upanel report: interactive 3-D view of the last snapshot (three.js from Debian libjs-three).
// Positions and colours arrive as base64 Float32/Uint8 arrays computed by the report code.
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

  var bodyGeometry = new THREE.BufferGeometry();
  bodyGeometry.setAttribute('position', new THREE.BufferAttribute(floats(scene3d.body.positions), 3));
  var colours = bytes(scene3d.body.colours);
  var unit = new Float32Array(colours.length);
  for (var i = 0; i < colours.length; i++) unit[i] = colours[i] / 255;
  bodyGeometry.setAttribute('color', new THREE.BufferAttribute(unit, 3));
  bodyGeometry.computeVertexNormals();
  var body = new THREE.Mesh(bodyGeometry, new THREE.MeshLambertMaterial({
    vertexColors: THREE.VertexColors, side: THREE.DoubleSide,
    polygonOffset: true, polygonOffsetFactor: 1, polygonOffsetUnits: 1
  }));
  scene.add(body);

  var edges = null;
  if (scene3d.edges.vertices > 0) {
    var edgeGeometry = new THREE.BufferGeometry();
    edgeGeometry.setAttribute('position', new THREE.BufferAttribute(floats(scene3d.edges.positions), 3));
    edges = new THREE.LineSegments(edgeGeometry, new THREE.LineBasicMaterial({ color: 0x26303d, transparent: true, opacity: 0.22 }));
    scene.add(edges);
  }
  var wake = null;
  if (scene3d.wake.vertices > 0) {
    var wakeGeometry = new THREE.BufferGeometry();
    wakeGeometry.setAttribute('position', new THREE.BufferAttribute(floats(scene3d.wake.positions), 3));
    wake = new THREE.Mesh(wakeGeometry, new THREE.MeshBasicMaterial({
      color: 0x7d93ab, transparent: true, opacity: 0.2, side: THREE.DoubleSide, depthWrite: false
    }));
    scene.add(wake);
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
      var target = event.target.getAttribute('data-toggle') === 'wake' ? wake : edges;
      if (target) target.visible = event.target.checked;
      draw();
    });
  }
  resize();
  view('iso');
})();
