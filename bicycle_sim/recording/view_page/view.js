// bicycle_sim view: draws window.BICYCLE_RUN (run-data.js) with three.js (r58, from pydy).
//
// The data is in the page's axes already (X = n1 forward, Y = -n3 up, Z = n2 right: see
// bicycle_sim/recording/view.py); every body is an Object3D whose matrix is set from the
// recorded rotation (row-major 3x3) and origin, so its shapes are drawn in the body's frame.
// window.bicycleView exposes the state (seek, play, pause, the objects) for tests.
(function () {
  'use strict';
  var run = window.BICYCLE_RUN;
  var n = run.samples, times = run.time, duration = times[n - 1];
  var view = {ready: false, time: 0, playing: false, speed: run.speed, follow: true,
              renderer: null, frames: 0, pose: {}};
  window.bicycleView = view;

  // ---- the renderer (WebGL; the canvas renderer where WebGL is missing) ----
  var renderer, holder = document.getElementById('renderer');
  try {
    renderer = new THREE.WebGLRenderer({antialias: true, preserveDrawingBuffer: true});
    view.renderer = 'webgl';
  } catch (e) {
    renderer = new THREE.CanvasRenderer();
    view.renderer = 'canvas';
  }
  renderer.setClearColor(new THREE.Color(0xdfe8f0), 1);
  holder.appendChild(renderer.domElement);
  var scene = new THREE.Scene();
  var camera = new THREE.PerspectiveCamera(40, 1, 0.2, 2000);
  scene.add(new THREE.AmbientLight(0x606060));
  var sun = new THREE.DirectionalLight(0xffffff, 0.6);
  sun.position.set(-3, 10, -5);
  scene.add(sun);
  var fill = new THREE.DirectionalLight(0xffffff, 0.25);
  fill.position.set(4, 3, 6);
  scene.add(fill);

  function vec(a, i) { return new THREE.Vector3(a[3 * i], a[3 * i + 1], a[3 * i + 2]); }
  function lambert(color) {   // ambient: the colour too (r58's default is white)
    return new THREE.MeshLambertMaterial({color: color, ambient: color});
  }

  // A cylinder of radius r from a to b (local Vector3s), its matrix built from a basis.
  function tube(a, b, r, material) {
    var d = b.clone().sub(a), len = d.length();
    var mesh = new THREE.Mesh(new THREE.CylinderGeometry(r, r, len, 12), material);
    var y = d.clone().divideScalar(len);
    var helper = Math.abs(y.x) < 0.9 ? new THREE.Vector3(1, 0, 0) : new THREE.Vector3(0, 0, 1);
    var x = new THREE.Vector3().crossVectors(y, helper).normalize();
    var z = new THREE.Vector3().crossVectors(x, y);
    var m = a.clone().add(b).multiplyScalar(0.5);
    mesh.matrixAutoUpdate = false;
    mesh.matrix.set(x.x, y.x, z.x, m.x, x.y, y.y, z.y, m.y, x.z, y.z, z.z, m.z, 0, 0, 0, 1);
    return mesh;
  }

  function sphere(p, r, material) {
    var mesh = new THREE.Mesh(new THREE.SphereGeometry(r, 16, 12), material);
    mesh.position.copy(p);
    return mesh;
  }

  // A wheel in its frame: axle along local Z, the wheel plane local XY.
  function wheel(radius) {
    var body = new THREE.Object3D(), tyre = 0.022, spokes = 12;
    body.add(new THREE.Mesh(new THREE.TorusGeometry(radius - tyre, tyre, 12, 48),
                            lambert(0x2b2b2b)));
    var rim = new THREE.Mesh(new THREE.TorusGeometry(radius - 2.4 * tyre, 0.008, 6, 48),
                             lambert(0xb0b0b0));
    body.add(rim);
    var hub = new THREE.Mesh(new THREE.CylinderGeometry(0.025, 0.025, 0.1, 12),
                             lambert(0x777777));
    hub.rotation.x = Math.PI / 2;
    body.add(hub);
    var origin = new THREE.Vector3(0, 0, 0);
    for (var k = 0; k < spokes; k++) {
      var angle = 2 * Math.PI * k / spokes, rr = radius - 2.4 * tyre;
      var end = new THREE.Vector3(rr * Math.cos(angle), rr * Math.sin(angle), 0);
      // one red spoke, so that the rotation shows
      body.add(tube(origin, end, k === 0 ? 0.008 : 0.003,
                    lambert(k === 0 ? 0xd62728 : 0x999999)));
    }
    return body;
  }

  var shapes = run.shapes, V = function (a) { return new THREE.Vector3(a[0], a[1], a[2]); };
  var O = new THREE.Vector3(0, 0, 0), UP = new THREE.Vector3(0, 1, 0);
  var blue = lambert(0x2e6db4), orange = lambert(0xe67e22), black = lambert(0x222222);

  // The rear frame (body C, origin at the rear wheel centre): rear triangle to the steer
  // axis, the head tube along the steer axis (local -Y is the model's c3, down), the rider's
  // and frame's mass centre.
  var rearFrame = new THREE.Object3D();
  var rs = V(shapes.rear_steer_point), rm = V(shapes.rear_mass_centre);
  rearFrame.add(tube(O, rs, 0.018, blue));
  rearFrame.add(tube(O, rm, 0.018, blue));
  rearFrame.add(tube(rm, rs, 0.018, blue));
  rearFrame.add(tube(rs.clone().add(UP.clone().multiplyScalar(-0.12)),
                     rs.clone().add(UP.clone().multiplyScalar(0.12)), 0.026, blue));
  rearFrame.add(sphere(rm, 0.045, black));

  // The front frame (body E, origin at the front wheel centre): the fork from the axle to
  // the foot of its perpendicular on the steer axis, the steerer up the axis, a handlebar.
  var frontFrame = new THREE.Object3D();
  var fs = V(shapes.front_steer_point), fm = V(shapes.front_mass_centre);
  var foot = new THREE.Vector3(fs.x, 0, fs.z), top = fs.clone().add(UP.clone().multiplyScalar(0.2));
  frontFrame.add(tube(O, foot, 0.014, orange));
  frontFrame.add(tube(foot, top, 0.016, orange));
  frontFrame.add(tube(top.clone().add(new THREE.Vector3(0, 0, -0.25)),
                      top.clone().add(new THREE.Vector3(0, 0, 0.25)), 0.014, orange));
  frontFrame.add(sphere(fm, 0.03, black));

  var bodies = {rear_frame: rearFrame, rear_wheel: wheel(shapes.rear_radius),
                front_frame: frontFrame, front_wheel: wheel(shapes.front_radius)};
  var origins = {rear_frame: 'rear_centre', rear_wheel: 'rear_centre',
                 front_frame: 'front_centre', front_wheel: 'front_centre'};
  for (var name in bodies) {
    bodies[name].matrixAutoUpdate = false;
    scene.add(bodies[name]);
  }
  view.objects = bodies;

  // ---- the ground, its grid and the paths ----
  var lo = [Infinity, Infinity], hi = [-Infinity, -Infinity];
  ['rear_contact', 'front_contact'].forEach(function (key) {
    for (var i = 0; i < n; i++) {
      lo[0] = Math.min(lo[0], run[key][3 * i]); hi[0] = Math.max(hi[0], run[key][3 * i]);
      lo[1] = Math.min(lo[1], run[key][3 * i + 2]); hi[1] = Math.max(hi[1], run[key][3 * i + 2]);
    }
  });
  var margin = 15;
  var gx0 = Math.floor(lo[0] - margin), gx1 = Math.ceil(hi[0] + margin);
  var gz0 = Math.floor(lo[1] - margin), gz1 = Math.ceil(hi[1] + margin);
  // The ground is pushed back in depth (polygon offset) so that the grid and the paths on it
  // win everywhere, also with a 16-bit depth buffer (software WebGL).
  var groundMaterial = lambert(0xc9d6b8);
  groundMaterial.polygonOffset = true;
  groundMaterial.polygonOffsetFactor = 4;
  groundMaterial.polygonOffsetUnits = 4;
  var ground = new THREE.Mesh(new THREE.PlaneGeometry(gx1 - gx0, gz1 - gz0), groundMaterial);
  ground.rotation.x = -Math.PI / 2;
  ground.position.set((gx0 + gx1) / 2, -0.002, (gz0 + gz1) / 2);
  scene.add(ground);
  // A 1 m grid of 1 m pieces: long lines that pass behind the camera are dropped by some
  // WebGL implementations (SwiftShader), short ones are clipped properly
  // (5 m, 25 m ... over large grounds: at most about 80000 pieces).
  var grid = new THREE.Geometry(), step = 1;
  while ((gx1 - gx0) * (gz1 - gz0) / (step * step) > 40000) step *= 5;
  gx0 = step * Math.floor(gx0 / step); gz0 = step * Math.floor(gz0 / step);
  for (var gx = gx0; gx <= gx1; gx += step) {
    for (var gz = gz0; gz <= gz1; gz += step) {
      if (gz + step <= gz1) {
        grid.vertices.push(new THREE.Vector3(gx, 0.001, gz),
                           new THREE.Vector3(gx, 0.001, gz + step));
      }
      if (gx + step <= gx1) {
        grid.vertices.push(new THREE.Vector3(gx, 0.001, gz),
                           new THREE.Vector3(gx + step, 0.001, gz));
      }
    }
  }
  scene.add(new THREE.Line(grid, new THREE.LineBasicMaterial({color: 0x8fa37c}),
                           THREE.LinePieces));

  // Each contact's path, one line per episode; travelled vertices dark, the rest pale.
  var paths = [];
  function path(key, done, todo, lift) {
    run.episodes.forEach(function (ep) {
      var g = new THREE.Geometry();
      for (var i = ep[0]; i < ep[1]; i++) {
        g.vertices.push(new THREE.Vector3(run[key][3 * i], lift, run[key][3 * i + 2]));
        g.colors.push(new THREE.Color(todo));
      }
      if (g.vertices.length < 2) return;
      var line = new THREE.Line(g, new THREE.LineBasicMaterial(
        {vertexColors: THREE.VertexColors, linewidth: 2}));
      scene.add(line);
      paths.push({geometry: g, start: ep[0], done: new THREE.Color(done),
                  todo: new THREE.Color(todo), shown: -1});
    });
  }
  path('rear_contact', 0x1f3a93, 0x9fb0d8, 0.003);
  path('front_contact', 0x9b59b6, 0xd5bfe0, 0.004);

  function showPaths(index) {
    paths.forEach(function (p) {
      var k = Math.max(-1, Math.min(p.geometry.vertices.length - 1, index - p.start));
      if (k === p.shown) return;
      for (var j = 0; j < p.geometry.colors.length; j++) {
        p.geometry.colors[j].copy(j <= k ? p.done : p.todo);
      }
      p.geometry.colorsNeedUpdate = true;
      p.shown = k;
    });
  }

  // Where the bicycle fell: a red ring on the ground at the rear contact, shown after it.
  var fallMark = null, fall = run.fall;
  if (fall) {
    fallMark = new THREE.Mesh(new THREE.TorusGeometry(0.5, 0.012, 8, 48), lambert(0xc0392b));
    fallMark.rotation.x = Math.PI / 2;
    fallMark.position.set(run.rear_contact[3 * fall.index], 0.01,
                          run.rear_contact[3 * fall.index + 2]);
    fallMark.visible = false;
    scene.add(fallMark);
  }

  // ---- the state at a time ----
  // Sample index i with times[i] <= t < times[i + 1] and the weight of sample i + 1 (0 at a
  // sample's time, and at the last sample of an episode: no interpolation across a reset).
  var episodeEnd = {};
  run.episodes.forEach(function (ep) { episodeEnd[ep[1] - 1] = true; });
  function sampleAt(t) {
    var a = 0, b = n - 1;
    if (t >= times[b]) return [b, 0];
    while (b - a > 1) {
      var m = (a + b) >> 1;
      if (times[m] <= t) a = m; else b = m;
    }
    if (episodeEnd[a]) return [a, 0];
    return [a, Math.max(0, (t - times[a]) / (times[a + 1] - times[a]))];
  }
  function mix(key, stride, i, w, k) {
    var x = run[key][stride * i + k];
    return w === 0 ? x : x + w * (run[key][stride * (i + 1) + k] - x);
  }

  // Rotations between samples: quaternion slerp (a wheel turns up to a few radians between
  // samples at low publication rates; interpolated matrix entries would shrink it).
  function quaternion(a, o) {   // [w, x, y, z] of the row-major rotation a[o .. o + 8]
    var m00 = a[o], m01 = a[o + 1], m02 = a[o + 2], m10 = a[o + 3], m11 = a[o + 4],
        m12 = a[o + 5], m20 = a[o + 6], m21 = a[o + 7], m22 = a[o + 8], tr = m00 + m11 + m22, r;
    if (tr > 0) {
      r = 2 * Math.sqrt(1 + tr);
      return [r / 4, (m21 - m12) / r, (m02 - m20) / r, (m10 - m01) / r];
    } else if (m00 > m11 && m00 > m22) {
      r = 2 * Math.sqrt(1 + m00 - m11 - m22);
      return [(m21 - m12) / r, r / 4, (m01 + m10) / r, (m02 + m20) / r];
    } else if (m11 > m22) {
      r = 2 * Math.sqrt(1 + m11 - m00 - m22);
      return [(m02 - m20) / r, (m01 + m10) / r, r / 4, (m12 + m21) / r];
    }
    r = 2 * Math.sqrt(1 + m22 - m00 - m11);
    return [(m10 - m01) / r, (m02 + m20) / r, (m12 + m21) / r, r / 4];
  }
  function slerp(a, b, t) {
    var d = a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3], k, ka, kb;
    if (d < 0) { b = [-b[0], -b[1], -b[2], -b[3]]; d = -d; }
    if (d > 1 - 1e-12) { ka = 1 - t; kb = t; } else {   // (nearly) equal: a plain blend
      k = Math.acos(d);
      ka = Math.sin((1 - t) * k) / Math.sin(k);
      kb = Math.sin(t * k) / Math.sin(k);
    }
    var q = [ka * a[0] + kb * b[0], ka * a[1] + kb * b[1], ka * a[2] + kb * b[2],
             ka * a[3] + kb * b[3]];
    var len = Math.sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    return [q[0] / len, q[1] / len, q[2] / len, q[3] / len];
  }
  function rotationAt(key, i, w) {   // row-major 3x3 of sample i, or between i and i + 1
    if (w === 0) return run[key].slice(9 * i, 9 * i + 9);
    var q = slerp(quaternion(run[key], 9 * i), quaternion(run[key], 9 * i + 9), w);
    var qw = q[0], x = q[1], y = q[2], z = q[3];
    return [1 - 2 * (y * y + z * z), 2 * (x * y - qw * z), 2 * (x * z + qw * y),
            2 * (x * y + qw * z), 1 - 2 * (x * x + z * z), 2 * (y * z - qw * x),
            2 * (x * z - qw * y), 2 * (y * z + qw * x), 1 - 2 * (x * x + y * y)];
  }

  var target = new THREE.Vector3();
  function setState(t) {
    var s = sampleAt(t), i = s[0], w = s[1];
    for (var name in bodies) {
      var R = rotationAt(name, i, w), p = [];
      for (var k = 0; k < 3; k++) p.push(mix(origins[name], 3, i, w, k));
      bodies[name].matrix.set(R[0], R[1], R[2], p[0], R[3], R[4], R[5], p[1],
                              R[6], R[7], R[8], p[2], 0, 0, 0, 1);
      bodies[name].matrixWorldNeedsUpdate = true;
      // The numbers themselves (doubles; the matrices hold them as float32)
      view.pose[name] = {origin: p, rotation: R};
    }
    showPaths(i);
    target.set((mix('rear_centre', 3, i, w, 0) + mix('front_centre', 3, i, w, 0)) / 2,
               (mix('rear_centre', 3, i, w, 1) + mix('front_centre', 3, i, w, 1)) / 2,
               (mix('rear_centre', 3, i, w, 2) + mix('front_centre', 3, i, w, 2)) / 2);
    var fallen = fall && t >= fall.time;
    if (fallMark) fallMark.visible = !!fallen;
    var banner = document.getElementById('fallen');
    banner.style.display = fallen ? 'block' : 'none';
    if (fallen) {
      banner.textContent = 'fell at t = ' + fall.time.toFixed(3) + ' s (' +
        (fall.reason === 'steer' ? 'steer beyond its limit' : 'roll beyond the fall angle') + ')';
    }
    document.getElementById('clock').textContent =
      't = ' + t.toFixed(3) + ' s / ' + duration.toFixed(3) + ' s';
    view.index = i;
    view.weight = w;
  }

  // ---- the camera: orbits the bicycle (drag, wheel), follows it unless unticked ----
  var orbit = {azimuth: 4.45, elevation: 0.38, distance: 4.5};
  var fixedTarget = null;
  view.orbit = orbit;   // azimuth from X towards Z, elevation [rad], distance [m]
  function placeCamera() {
    var c = view.follow || !fixedTarget ? target : fixedTarget;
    var ce = Math.cos(orbit.elevation);
    camera.position.set(c.x + orbit.distance * ce * Math.cos(orbit.azimuth),
                        c.y + orbit.distance * Math.sin(orbit.elevation),
                        c.z + orbit.distance * ce * Math.sin(orbit.azimuth));
    camera.lookAt(c);
  }

  function resize() {
    var w = window.innerWidth, h = window.innerHeight;
    renderer.setSize(w, h);
    camera.aspect = w / h;
    camera.updateProjectionMatrix();
    render();
  }

  function render() {
    placeCamera();
    renderer.render(scene, camera);
    view.frames += 1;
  }

  // ---- controls ----
  var slider = document.getElementById('slider'), play = document.getElementById('play');
  var speedSelect = document.getElementById('speed'), follow = document.getElementById('follow');
  slider.max = String(duration);
  var speeds = [0.1, 0.25, 0.5, 1, 2, 4, 10];
  if (speeds.indexOf(run.speed) < 0) speeds.push(run.speed);
  speeds.sort(function (a, b) { return a - b; }).forEach(function (s) {
    var option = document.createElement('option');
    option.value = String(s);
    option.textContent = s + 'x';
    if (s === run.speed) option.selected = true;
    speedSelect.appendChild(option);
  });

  view.seek = function (t) {
    view.time = Math.max(0, Math.min(duration, Number(t)));
    slider.value = String(view.time);
    setState(view.time);
    render();
    return view.time;
  };
  view.play = function () {
    if (view.time >= duration) view.seek(0);
    view.playing = true;
    play.textContent = 'Pause';
    last = null;
  };
  view.pause = function () {
    view.playing = false;
    play.textContent = 'Play';
  };
  view.setSpeed = function (s) {
    view.speed = Number(s);
    speedSelect.value = String(view.speed);
  };
  // Screen position [px] of a point (page axes) with the current camera (for tests).
  view.screenOf = function (x, y, z) {
    var v = new THREE.Projector().projectVector(new THREE.Vector3(x, y, z), camera);
    return [(v.x + 1) / 2 * window.innerWidth, (1 - v.y) / 2 * window.innerHeight];
  };

  play.addEventListener('click', function () { view.playing ? view.pause() : view.play(); });
  slider.addEventListener('input', function () { view.seek(slider.value); });
  speedSelect.addEventListener('change', function () { view.setSpeed(speedSelect.value); });
  follow.addEventListener('change', function () {
    view.follow = follow.checked;
    fixedTarget = target.clone();
    render();
  });
  document.addEventListener('keydown', function (e) {
    if (e.key === ' ' && e.target.tagName !== 'INPUT' && e.target.tagName !== 'SELECT') {
      e.preventDefault();
      view.playing ? view.pause() : view.play();
    }
  });
  var drag = null;
  renderer.domElement.addEventListener('mousedown', function (e) { drag = [e.clientX, e.clientY]; });
  window.addEventListener('mouseup', function () { drag = null; });
  window.addEventListener('mousemove', function (e) {
    if (!drag) return;
    orbit.azimuth += (e.clientX - drag[0]) * 0.01;
    orbit.elevation = Math.max(0.02, Math.min(1.5, orbit.elevation + (e.clientY - drag[1]) * 0.01));
    drag = [e.clientX, e.clientY];
    render();
  });
  renderer.domElement.addEventListener('wheel', function (e) {
    e.preventDefault();
    orbit.distance = Math.max(1, Math.min(200, orbit.distance * Math.exp(e.deltaY * 0.001)));
    render();
  }, {passive: false});
  window.addEventListener('resize', resize);

  var last = null;
  function tick(now) {
    if (view.playing) {
      if (last !== null) {
        var t = view.time + (now - last) / 1000 * view.speed;
        if (t >= duration) { t = duration; view.pause(); }
        view.seek(t);
      }
      last = now;
    }
    window.requestAnimationFrame(tick);
  }

  // ---- the run's summary ----
  document.getElementById('title').textContent = 'bicycle_sim view: ' + run.file;
  document.getElementById('summary').textContent =
    duration.toFixed(3) + ' s, ' + n + ' samples; distance ' + run.distance.toFixed(2) +
    ' m; speed ' + run.speed_range[0].toFixed(2) + ' .. ' + run.speed_range[1].toFixed(2) +
    ' m/s; max |roll| ' + (run.max_roll * 180 / Math.PI).toFixed(1) + ' deg; ' +
    (fall ? 'fell at ' + fall.time.toFixed(3) + ' s (' + fall.reason + ')' : 'did not fall') +
    (run.episodes.length > 1 ? '; ' + (run.episodes.length - 1) + ' resets' : '');
  if (view.renderer !== 'webgl') {
    document.getElementById('message').textContent =
      'WebGL is not available: drawn with the (slower) canvas renderer';
  }

  setState(0);
  resize();
  view.ready = true;
  window.requestAnimationFrame(tick);
}());
