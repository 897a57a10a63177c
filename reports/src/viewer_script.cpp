// The 3D viewer's own script, written into every report folder as viewer/ccm_viewer.js beside
// Debian's three.js (viewer_assets.hpp).
#include "viewer_assets.hpp"

namespace ccm::reports::detail {

std::string_view viewer_script() {
  return R"ccm_js(
// ccm-suite's 3D viewer: two methods (or a method and the reference) side by side, one camera
// shared by both halves (orbit with the mouse), a pose slider, self-intersecting faces in
// magenta. Data scripts (viewer/data/*.js) are loaded on demand by <script> elements, which
// work from file:// where fetch() does not. The URL's fragment selects a state, e.g.
// #view3d=cylinder/bend&frame=2&left=lbs&right=ccm, so a link (or a test) can open one; with
// &selftest=F the page afterwards moves the slider to frame F and records both pictures.
// Results for tests are written as data-viewer-* attributes on <body>.
(function () {
  'use strict';
  var root = document.getElementById('ccm-viewer');
  if (!root) return;
  var body = document.body;
  function status(name, value) { body.setAttribute('data-viewer-' + name, String(value)); }
  function message(text) { document.getElementById('ccm-viewer-message').textContent = text; }
  if (typeof THREE === 'undefined' || typeof THREE.OrbitControls === 'undefined') {
    message('three.js did not load: the viewer/ folder of the report is incomplete.');
    status('ready', 'no-three');
    return;
  }
  var animations = JSON.parse(root.getAttribute('data-animations'));
  var params = {};
  location.hash.replace(/^#/, '').split('&').forEach(function (part) {
    var eq = part.indexOf('=');
    if (eq > 0) params[decodeURIComponent(part.slice(0, eq))] = decodeURIComponent(part.slice(eq + 1));
  });

  var canvas = document.getElementById('ccm-viewer-canvas');
  var animationSelect = document.getElementById('ccm-viewer-animation');
  var sideSelects = [document.getElementById('ccm-viewer-left'),
                     document.getElementById('ccm-viewer-right')];
  var slider = document.getElementById('ccm-viewer-frame');
  var frameLabel = document.getElementById('ccm-viewer-frame-label');
  var highlight = document.getElementById('ccm-viewer-si');
  var captions = [document.getElementById('ccm-viewer-caption-left'),
                  document.getElementById('ccm-viewer-caption-right')];

  var renderer;
  try {
    renderer = new THREE.WebGLRenderer({canvas: canvas, antialias: true,
                                        preserveDrawingBuffer: true});
  } catch (error) {
    message('this browser cannot draw WebGL here (' + error.message + '): the pictures below ' +
            'show every frame');
    status('ready', 'no-webgl');
    return;
  }
  renderer.setPixelRatio(1);
  var background = new THREE.Color(0.92, 0.92, 0.92);
  renderer.setClearColor(background, 1);
  var camera = new THREE.PerspectiveCamera(30, 1, 0.01, 1000);
  var controls = new THREE.OrbitControls(camera, canvas);
  var halves = [];  // per side: scene, mesh, highlight mesh, geometry
  for (var s = 0; s < 2; ++s) {
    var scene = new THREE.Scene();
    scene.add(new THREE.AmbientLight(0xffffff, 0.35));
    var light = new THREE.DirectionalLight(0xffffff, 0.75);
    light.position.set(0.4, 0.8, 1.0);
    scene.add(light);
    halves.push({scene: scene, mesh: null, marked: null});
  }
  var data = null;       // the shown animation's data
  var triangles = null;  // Uint32Array

  function bytes(text) {
    var binary = atob(text);
    var out = new Uint8Array(binary.length);
    for (var i = 0; i < binary.length; ++i) out[i] = binary.charCodeAt(i);
    return out;
  }
  function row(label) {
    for (var i = 0; i < data.rows.length; ++i) if (data.rows[i].label === label) return data.rows[i];
    return null;
  }

  function build() {
    triangles = new Uint32Array(bytes(data.triangles).buffer);
    halves.forEach(function (half) {
      if (half.mesh) { half.scene.remove(half.mesh); half.scene.remove(half.marked); }
      var geometry = new THREE.BufferGeometry();
      var position = new THREE.BufferAttribute(new Float32Array(data.vertices * 3), 3);
      geometry.setAttribute('position', position);
      geometry.setIndex(new THREE.BufferAttribute(triangles, 1));
      half.mesh = new THREE.Mesh(geometry, new THREE.MeshLambertMaterial(
          {color: 0x8c94a6, side: THREE.DoubleSide}));
      var marked = new THREE.BufferGeometry();
      marked.setAttribute('position', position);  // shared: moves with the mesh
      half.marked = new THREE.Mesh(marked, new THREE.MeshBasicMaterial(
          {color: 0xff00ff, side: THREE.DoubleSide, polygonOffset: true,
           polygonOffsetFactor: -2, polygonOffsetUnits: -2}));
      half.scene.add(half.mesh);
      half.scene.add(half.marked);
    });
    // Looking along -z across the bend plane, as the report's side view does.
    var o = data.origin, e = data.extent;
    var centre = new THREE.Vector3(o[0] + e[0] / 2, o[1] + e[1] / 2, o[2] + e[2] / 2);
    var radius = 0.5 * Math.sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2]);
    camera.position.set(centre.x, centre.y, centre.z + radius / Math.tan(15 * Math.PI / 180));
    camera.near = radius / 100;
    camera.far = radius * 100;
    controls.target.copy(centre);
    controls.update();
    slider.max = String(data.frames.length - 1);
    sideSelects.forEach(function (select, side) {
      var wanted = params[side ? 'right' : 'left'] || select.value;
      select.innerHTML = '';
      data.rows.forEach(function (r) {
        var option = document.createElement('option');
        option.value = option.textContent = r.label;
        select.appendChild(option);
      });
      var fallback = side ? (row('ccm') ? 'ccm' : data.rows[data.rows.length - 1].label)
                          : (row('reference') ? 'reference' : data.rows[0].label);
      select.value = row(wanted) ? wanted : fallback;
    });
  }

  function show(frame) {
    var o = data.origin, e = data.extent;
    halves.forEach(function (half, side) {
      var r = row(sideSelects[side].value);
      var encoded = r ? r.positions[frame] : null;
      half.mesh.visible = half.marked.visible = !!encoded;
      captions[side].textContent = (r ? r.label : '') + (encoded ? '' : ' (no picture: the frame failed)');
      if (!encoded) return;
      var q = new Uint16Array(bytes(encoded).buffer);
      var position = half.mesh.geometry.getAttribute('position');
      var p = position.array;
      for (var i = 0; i < q.length; ++i) p[i] = o[i % 3] + e[i % 3] * q[i] / 65535;
      position.needsUpdate = true;
      half.mesh.geometry.computeVertexNormals();
      half.mesh.geometry.computeBoundingSphere();
      var faces = highlight.checked ? r.intersecting[frame] : [];
      var index = new Uint32Array(faces.length * 3);
      for (var f = 0; f < faces.length; ++f)
        for (var k = 0; k < 3; ++k) index[3 * f + k] = triangles[3 * faces[f] + k];
      half.marked.geometry.setIndex(new THREE.BufferAttribute(index, 1));
      half.marked.geometry.computeBoundingSphere();
      captions[side].textContent += faces.length ? ' - ' + faces.length + ' self-intersecting faces' : '';
    });
    slider.value = String(frame);
    frameLabel.textContent = data.frames[frame];
    draw();
  }

  function draw() {
    var width = canvas.clientWidth || canvas.width, height = canvas.clientHeight || canvas.height;
    if (canvas.width !== width || canvas.height !== height) renderer.setSize(width, height, false);
    camera.aspect = (width / 2) / height;
    camera.updateProjectionMatrix();
    renderer.setScissorTest(true);
    halves.forEach(function (half, side) {
      var x = side * Math.floor(width / 2);
      renderer.setViewport(x, 0, Math.floor(width / 2), height);
      renderer.setScissor(x, 0, Math.floor(width / 2), height);
      renderer.render(half.scene, camera);
    });
  }

  // What the canvas shows, for tests: covered pixels and a checksum of the picture.
  function picture() {
    var gl = renderer.getContext();
    var width = gl.drawingBufferWidth, height = gl.drawingBufferHeight;
    var pixels = new Uint8Array(width * height * 4);
    gl.readPixels(0, 0, width, height, gl.RGBA, gl.UNSIGNED_BYTE, pixels);
    var bg = [Math.round(background.r * 255), Math.round(background.g * 255),
              Math.round(background.b * 255)];
    var covered = 0, hash = 2166136261;
    for (var i = 0; i < pixels.length; i += 4) {
      if (Math.abs(pixels[i] - bg[0]) > 3 || Math.abs(pixels[i + 1] - bg[1]) > 3 ||
          Math.abs(pixels[i + 2] - bg[2]) > 3) ++covered;
      hash = Math.imul(hash ^ pixels[i] ^ (pixels[i + 1] << 8) ^ (pixels[i + 2] << 16), 16777619) >>> 0;
    }
    return {covered: covered, hash: hash};
  }

  function open(key) {
    var entry = null;
    animations.forEach(function (a) { if (a.key === key) entry = a; });
    if (!entry) entry = animations[0];
    animationSelect.value = entry.key;
    var start = function () {
      data = window.ccmViewerData[entry.key];
      build();
      var frame = Math.min(Math.max(parseInt(params.frame || '0', 10) || 0, 0), data.frames.length - 1);
      show(frame);
      var first = picture();
      status('frame', frame);
      status('covered', first.covered);
      status('hash', first.hash);
      if (params.selftest !== undefined) {
        // Move the slider as a user does and let its input event redraw.
        slider.value = params.selftest;
        slider.dispatchEvent(new Event('input'));
        var second = picture();
        status('slider-frame', slider.value);
        status('slider-covered', second.covered);
        status('slider-hash', second.hash);
      }
      status('ready', 'yes');
    };
    if (window.ccmViewerData && window.ccmViewerData[entry.key]) return start();
    message('loading ' + entry.key + ' ...');
    var script = document.createElement('script');
    script.src = entry.src;
    script.onload = function () { message(''); start(); };
    script.onerror = function () {
      message('cannot load ' + entry.src + ': the report folder is incomplete');
      status('ready', 'no-data');
    };
    document.head.appendChild(script);
  }

  animations.forEach(function (a) {
    var option = document.createElement('option');
    option.value = option.textContent = a.key;
    animationSelect.appendChild(option);
  });
  animationSelect.addEventListener('change', function () {
    params.left = sideSelects[0].value;
    params.right = sideSelects[1].value;
    params.frame = slider.value;
    open(animationSelect.value);
  });
  slider.addEventListener('input', function () { if (data) show(parseInt(slider.value, 10)); });
  sideSelects.concat([highlight]).forEach(function (control) {
    control.addEventListener('change', function () { if (data) show(parseInt(slider.value, 10)); });
  });
  controls.addEventListener('change', function () { if (data) draw(); });
  window.addEventListener('resize', function () { if (data) draw(); });
  open(params.view3d || animations[0].key);
  // A link to a state scrolls to the viewer (&scroll=0 does not: headless screenshots of a
  // scrolled page come out blank); its offset is recorded for cropping a screenshot.
  status('top', Math.round(root.getBoundingClientRect().top + window.scrollY));
  if (params.view3d && params.scroll !== '0') document.getElementById('viewer3d').scrollIntoView();
})();
)ccm_js";
}

}  // namespace ccm::reports::detail
