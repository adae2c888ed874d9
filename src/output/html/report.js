// shoal report page: top-down replay, linked plots, summary table.
// World frame: x north, y east (metres), heading psi clockwise from north.
// Screen: north up, east right.
(function () {
  'use strict';

  // ---------- data ----------
  var INIT_START = performance.now();
  var D = JSON.parse(document.getElementById('shoal-data').textContent);
  function bytes(s) {
    var bin = atob(s || ''), n = bin.length, u = new Uint8Array(n);
    for (var i = 0; i < n; i++) u[i] = bin.charCodeAt(i);
    return u.buffer;
  }
  function f32(s) { return new Float32Array(bytes(s)); }
  function u8(s) { return new Uint8Array(bytes(s)); }
  function u32(s) { return new Uint32Array(bytes(s)); }

  var VS = D.vehicles, NV = VS.length, NF = D.frames;
  var T = f32(D.t), X = f32(D.x), Y = f32(D.y), PSI = f32(D.psi), CON = u8(D.contact);
  var MEAS = D.meas ? { r: f32(D.meas.r), b: f32(D.meas.b) } : null;
  var SLOT = D.slot ? { x: f32(D.slot.x), y: f32(D.slot.y) } : null;
  var DET = D.detections ? { t: f32(D.detections.t), v: u32(D.detections.v), r: f32(D.detections.r), b: f32(D.detections.b), a: u8(D.detections.a) } : null;
  var OBST = D.obstacles || [];
  var STATES = D.contact_states, HELD = D.contact_held;
  var REPORTS = D.reports ? f32(D.reports) : null;
  // Depth, m, positive down, and the seabed's depth under each vehicle.
  var Z = D.z ? f32(D.z) : null, BOTTOM = D.bottom ? f32(D.bottom) : null;
  var T0 = T[0], T1 = T[NF - 1];
  var FRAME_DT = NF > 1 ? (T1 - T0) / (NF - 1) : 1;
  var PING_S = D.frame_dt_s || FRAME_DT;
  var BIG = NV > 60;

  var BG = [10, 18, 32];
  var LEADER = '#f5a524';
  var PALETTE = ['#38bdf8', '#a78bfa', '#34d399', '#f472b6', '#facc15', '#fb7185', '#2dd4bf', '#c084fc', '#60a5fa', '#a3e635'];
  var colorCache = {};
  var followers = [], missions = [];
  VS.forEach(function (v, i) { (v.target === null || v.target === undefined ? missions : followers).push(i); });
  var COLOR = VS.map(function (v, i) {
    if (v.target === null || v.target === undefined) return missions.length > 1 ? 'hsl(' + (35 + 12 * missions.indexOf(i)) + ',92%,56%)' : LEADER;
    var k = followers.indexOf(i);
    return followers.length <= PALETTE.length ? PALETTE[k] : 'hsl(' + Math.round((190 + k * 137.508) % 360) + ',75%,62%)';
  });
  var WAKE = COLOR.map(function (c) { return rgba(c, 0.45); });
  function rgba(css, a) {
    var c = parseColor(css);
    return 'rgba(' + c[0] + ',' + c[1] + ',' + c[2] + ',' + a + ')';
  }
  // CSS colour to [r, g, b], for the forms used here: #rrggbb and hsl(h,s%,l%).
  function parseColor(css) {
    var c = colorCache[css];
    if (c) return c;
    var m = /^#([0-9a-f]{2})([0-9a-f]{2})([0-9a-f]{2})$/i.exec(css);
    if (m) c = [parseInt(m[1], 16), parseInt(m[2], 16), parseInt(m[3], 16)];
    else {
      m = /^hsl\(([\d.]+),([\d.]+)%,([\d.]+)%\)$/.exec(css);
      var h = +m[1] / 360, sa = +m[2] / 100, l = +m[3] / 100;
      var q = l < 0.5 ? l * (1 + sa) : l + sa - l * sa, p = 2 * l - q;
      var ch = function (t) {
        t = t < 0 ? t + 1 : t > 1 ? t - 1 : t;
        var v = t < 1 / 6 ? p + (q - p) * 6 * t : t < 1 / 2 ? q : t < 2 / 3 ? p + (q - p) * (2 / 3 - t) * 6 : p;
        return Math.round(255 * v);
      };
      c = [ch(h + 1 / 3), ch(h), ch(h - 1 / 3)];
    }
    return (colorCache[css] = c);
  }

  // ---------- time and interpolation ----------
  var S = { t: T0, playing: false, speed: 1, follow: -1, cx: 0, cy: 0, scale: 1, dirty: true, last: null };
  function frameAt(t) {
    var u = (t - T0) / FRAME_DT;
    var i = Math.max(0, Math.min(NF - 1, Math.floor(u)));
    // Frames are uniform except perhaps the last one: correct by search.
    while (i + 1 < NF && T[i + 1] <= t) i++;
    while (i > 0 && T[i] > t) i--;
    var j = Math.min(NF - 1, i + 1);
    var a = j > i ? Math.max(0, Math.min(1, (t - T[i]) / (T[j] - T[i]))) : 0;
    return { i: i, j: j, a: a };
  }
  function lerpAngle(p, q, a) {
    var d = q - p; d = Math.atan2(Math.sin(d), Math.cos(d));
    return p + a * d;
  }
  // Pose of vehicle v at fractional frame fr: [north, east, psi].
  function pose(v, fr) {
    var k = fr.i * NV + v, l = fr.j * NV + v, a = fr.a;
    return [X[k] + a * (X[l] - X[k]), Y[k] + a * (Y[l] - Y[k]), lerpAngle(PSI[k], PSI[l], a)];
  }
  // Depth of vehicle v at fractional frame fr, m (NaN in a 2D run).
  function depthOf(v, fr, col) {
    col = col || Z;
    if (!col) return NaN;
    var k = fr.i * NV + v, l = fr.j * NV + v;
    return col[k] + fr.a * (col[l] - col[k]);
  }
  // The slot of follower v: the trace's slot columns if any, otherwise the
  // point from which the target is seen at R_com and B_com with the follower's
  // heading: slot = p_target - R_com (cos(psi + B_com), sin(psi + B_com)).
  function slotOf(v, fr, p) {
    var info = VS[v];
    if (SLOT) {
      var k = fr.i * NV + v, l = fr.j * NV + v;
      if (isNaN(SLOT.x[k])) return null;
      return [SLOT.x[k] + fr.a * (SLOT.x[l] - SLOT.x[k]), SLOT.y[k] + fr.a * (SLOT.y[l] - SLOT.y[k])];
    }
    if (info.target === null || info.target === undefined || !info.cmd) return null;
    var q = pose(info.target, fr), ang = p[2] + info.cmd[1] * Math.PI / 180;
    return [q[0] - info.cmd[0] * Math.cos(ang), q[1] - info.cmd[0] * Math.sin(ang)];
  }

  // ---------- view ----------
  var cv = document.getElementById('replay'), g = cv.getContext('2d');
  var W = 0, H = 0, DPR = 1;
  var bounds = (function () {
    var n0 = Infinity, n1 = -Infinity, e0 = Infinity, e1 = -Infinity;
    for (var k = 0; k < X.length; k++) {
      var x = X[k], y = Y[k];
      if (x === x) { if (x < n0) n0 = x; if (x > n1) n1 = x; }
      if (y === y) { if (y < e0) e0 = y; if (y > e1) e1 = y; }
    }
    VS.forEach(function (v) { v.waypoints.forEach(function (w) { n0 = Math.min(n0, w[0]); n1 = Math.max(n1, w[0]); e0 = Math.min(e0, w[1]); e1 = Math.max(e1, w[1]); }); });
    OBST.forEach(function (ring) { ring.forEach(function (q) { n0 = Math.min(n0, q[0]); n1 = Math.max(n1, q[0]); e0 = Math.min(e0, q[1]); e1 = Math.max(e1, q[1]); }); });
    if (!isFinite(n0)) { n0 = -50; n1 = 50; e0 = -50; e1 = 50; }
    return { n0: n0, n1: n1, e0: e0, e1: e1 };
  })();
  function resize() {
    DPR = window.devicePixelRatio || 1;
    var r = cv.getBoundingClientRect();
    W = Math.max(1, r.width); H = Math.max(1, r.height);
    cv.width = Math.round(W * DPR); cv.height = Math.round(H * DPR);
    plots.forEach(function (p) { p.resize(); });
    S.dirty = true;
  }
  // The tracks fit the part of the canvas above the side view.
  function fit() {
    var pad = 40, dn = Math.max(20, bounds.n1 - bounds.n0), de = Math.max(20, bounds.e1 - bounds.e0);
    var sh = sideH();
    S.scale = Math.min((W - 2 * pad) / de, (H - sh - 2 * pad) / dn);
    S.cx = (bounds.n0 + bounds.n1) / 2 - sh / 2 / S.scale; S.cy = (bounds.e0 + bounds.e1) / 2;
    S.dirty = true;
  }
  // World (north, east) to CSS pixels.
  function sx(e) { return W / 2 + (e - S.cy) * S.scale; }
  function sy(n) { return H / 2 - (n - S.cx) * S.scale; }
  function niceStep(raw) {
    var p = Math.pow(10, Math.floor(Math.log10(raw))), m = raw / p;
    return (m < 1.5 ? 1 : m < 3.5 ? 2 : m < 7.5 ? 5 : 10) * p;
  }
  function fmtM(v) { return Math.abs(v) >= 1000 ? (v / 1000).toFixed(v % 1000 === 0 ? 0 : 1) + ' km' : (+v.toFixed(3)) + ' m'; }

  // ---------- drawing the replay ----------
  function drawGrid() {
    var step = niceStep(70 / S.scale), major = step * 5;
    var e0 = S.cy - W / 2 / S.scale, e1 = S.cy + W / 2 / S.scale;
    var n0 = S.cx - H / 2 / S.scale, n1 = S.cx + H / 2 / S.scale;
    g.lineWidth = 1;
    for (var pass = 0; pass < 2; pass++) {
      g.strokeStyle = pass ? '#223553' : '#15223a';
      g.beginPath();
      var st = pass ? major : step;
      for (var e = Math.ceil(e0 / st) * st; e <= e1; e += st) { var x = Math.round(sx(e)) + 0.5; g.moveTo(x, 0); g.lineTo(x, H); }
      for (var n = Math.ceil(n0 / st) * st; n <= n1; n += st) { var y = Math.round(sy(n)) + 0.5; g.moveTo(0, y); g.lineTo(W, y); }
      g.stroke();
    }
    g.fillStyle = '#5f7290'; g.font = '11px system-ui, sans-serif';
    g.textAlign = 'left'; g.textBaseline = 'bottom';
    for (var e2 = Math.ceil(e0 / step) * step; e2 <= e1; e2 += step) g.fillText('E ' + (+e2.toFixed(6)), sx(e2) + 3, H - 3);
    g.textBaseline = 'top';
    for (var n2 = Math.ceil(n0 / step) * step; n2 <= n1; n2 += step) g.fillText('N ' + (+n2.toFixed(6)), 3, sy(n2) + 2);
  }
  function drawScaleBar() {
    var len = niceStep(120 / S.scale), px = len * S.scale, x0 = 16, y0 = H - 26 - sideH();
    g.strokeStyle = '#d6e2f0'; g.lineWidth = 2;
    g.beginPath(); g.moveTo(x0, y0 - 5); g.lineTo(x0, y0); g.lineTo(x0 + px, y0); g.lineTo(x0 + px, y0 - 5); g.stroke();
    g.fillStyle = '#d6e2f0'; g.font = '12px system-ui, sans-serif'; g.textAlign = 'center'; g.textBaseline = 'bottom';
    g.fillText(fmtM(len), x0 + px / 2, y0 - 3);
    // North arrow.
    var ax = W - 26, ay = 40;
    g.beginPath(); g.moveTo(ax, ay - 16); g.lineTo(ax + 7, ay + 4); g.lineTo(ax, ay); g.lineTo(ax - 7, ay + 4); g.closePath();
    g.fillStyle = '#d6e2f0'; g.fill();
    g.textBaseline = 'top'; g.fillText('N', ax, ay + 6);
  }
  // The world's obstacles (rocks, walls), filled, in one path.
  function drawObstacles() {
    if (!OBST.length) return;
    g.beginPath();
    OBST.forEach(function (ring) {
      ring.forEach(function (q, k) { if (k) g.lineTo(sx(q[1]), sy(q[0])); else g.moveTo(sx(q[1]), sy(q[0])); });
      g.closePath();
    });
    g.fillStyle = 'rgba(150, 128, 100, 0.55)'; g.fill();
    g.strokeStyle = '#c8b28e'; g.lineWidth = 1; g.stroke();
  }
  function drawMissions() {
    missions.forEach(function (v) {
      var info = VS[v], wps = info.waypoints;
      if (!wps.length) return;
      var col = COLOR[v];
      g.setLineDash([6, 5]); g.strokeStyle = rgba(col, 0.45); g.lineWidth = 1.25;
      g.beginPath();
      var s0 = info.start && info.start[0] === info.start[0] ? info.start : wps[0];
      g.moveTo(sx(s0[1]), sy(s0[0]));
      wps.forEach(function (w) { g.lineTo(sx(w[1]), sy(w[0])); });
      g.stroke(); g.setLineDash([]);
      var rad = Math.max(4, (info.watch_m || 0) * S.scale);
      g.font = 'bold 11px system-ui, sans-serif'; g.textAlign = 'left'; g.textBaseline = 'bottom';
      wps.forEach(function (w, k) {
        var x = sx(w[1]), y = sy(w[0]);
        g.beginPath(); g.arc(x, y, rad, 0, 2 * Math.PI);
        g.strokeStyle = rgba(col, 0.9); g.lineWidth = 1.5; g.stroke();
        g.fillStyle = rgba(col, 0.9); g.fillText(String(k + 1), x + rad + 2, y - 2);
      });
    });
  }
  // Full recorded paths, thinned to a fixed number of points per vehicle.
  var pathStep = Math.max(1, Math.ceil(NF * NV / 120000));
  function drawPaths(fr) {
    if (BIG && NV > 400) return;
    g.lineWidth = 1;
    for (var v = 0; v < NV; v++) {
      g.strokeStyle = rgba(COLOR[v], NV > 20 ? 0.14 : 0.3);
      g.beginPath();
      var started = false;
      for (var i = 0; i < NF; i += pathStep) {
        var k = i * NV + v; if (X[k] !== X[k]) { started = false; continue; }
        var x = sx(Y[k]), y = sy(X[k]);
        if (started) g.lineTo(x, y); else { g.moveTo(x, y); started = true; }
      }
      g.stroke();
    }
  }
  var WAKE_S = 30;
  function drawWakes(fr) {
    var span = Math.max(1, Math.round(WAKE_S / FRAME_DT));
    var pts = BIG ? 8 : 60, step = Math.max(1, Math.ceil(span / pts));
    g.lineCap = 'round';
    if (BIG) {
      g.lineWidth = 1;
      for (var u = 0; u < NV; u++) {
        var q = pose(u, fr); if (q[0] !== q[0]) continue;
        g.beginPath(); g.moveTo(sx(q[1]), sy(q[0]));
        for (var m = fr.i; m >= Math.max(0, fr.i - span); m -= step) {
          var kk = m * NV + u; if (X[kk] !== X[kk]) break;
          g.lineTo(sx(Y[kk]), sy(X[kk]));
        }
        g.strokeStyle = WAKE[u]; g.stroke();
      }
      g.lineCap = 'butt';
      return;
    }
    for (var v = 0; v < NV; v++) {
      var p = pose(v, fr), x1 = sx(p[1]), y1 = sy(p[0]);
      var seg = 0;
      for (var i = fr.i; i >= Math.max(0, fr.i - span); i -= step) {
        var k = i * NV + v; if (X[k] !== X[k]) break;
        var x = sx(Y[k]), y = sy(X[k]);
        var age = (fr.i - i) / span;
        g.strokeStyle = rgba(COLOR[v], 0.75 * (1 - age));
        g.lineWidth = BIG ? 1 : 2.5 * (1 - age) + 0.5;
        g.beginPath(); g.moveTo(x1, y1); g.lineTo(x, y); g.stroke();
        x1 = x; y1 = y; seg++;
      }
    }
    g.lineCap = 'butt';
  }
  // Large fleets: every fan in one path, filled and stroked once.
  function drawFansBatched(fr) {
    g.beginPath();
    followers.forEach(function (v) {
      var s = VS[v].sonar; if (!s) return;
      var p = pose(v, fr); if (p[0] !== p[0]) return;
      var x = sx(p[1]), y = sy(p[0]), th = p[2] - Math.PI / 2, h = Math.min(Math.PI, s.fov_deg * Math.PI / 360);
      var R = s.max_range_m * S.scale;
      g.moveTo(x, y); g.arc(x, y, R, th - h, th + h); g.closePath();
    });
    g.fillStyle = 'rgba(56,189,248,0.05)'; g.fill();
    g.strokeStyle = 'rgba(56,189,248,0.10)'; g.lineWidth = 1; g.stroke();
  }
  function drawFans(fr) {
    if (BIG) return drawFansBatched(fr);
    followers.forEach(function (v) {
      var s = VS[v].sonar; if (!s) return;
      var p = pose(v, fr); if (p[0] !== p[0]) return;
      var x = sx(p[1]), y = sy(p[0]), th = p[2] - Math.PI / 2, h = s.fov_deg * Math.PI / 360;
      var R = s.max_range_m * S.scale, r0 = s.min_range_m * S.scale;
      var c = CON[fr.i * NV + v], held = c === 1 || (c >= 3 && c <= 5);
      g.beginPath();
      if (s.fov_deg >= 360) { g.arc(x, y, R, 0, 2 * Math.PI); }
      else { g.moveTo(x + r0 * Math.cos(th - h), y + r0 * Math.sin(th - h)); g.arc(x, y, R, th - h, th + h); g.arc(x, y, r0, th + h, th - h, true); g.closePath(); }
      var grad = g.createRadialGradient(x, y, Math.max(0, r0), x, y, Math.max(1, R));
      grad.addColorStop(0, rgba(COLOR[v], held ? 0.22 : 0.10));
      grad.addColorStop(1, rgba(COLOR[v], 0.03));
      g.fillStyle = grad; g.fill();
      g.strokeStyle = rgba(COLOR[v], BIG ? 0.15 : 0.45); g.lineWidth = 1; g.stroke();
    });
  }
  function detectionPoint(p, r, b) {
    var a = p[2] + b;
    return [p[0] + r * Math.cos(a), p[1] + r * Math.sin(a)];
  }
  function drawDetections(fr) {
    if (DET) {
      var n = DET.t.length, t = S.t, lo = 0, hi = n;
      while (lo < hi) { var m = (lo + hi) >> 1; if (DET.t[m] <= t - PING_S) lo = m + 1; else hi = m; }
      for (var k = lo; k < n && DET.t[k] <= t + 1e-6; k++) {
        var v = DET.v[k], p = pose(v, fr), q = detectionPoint(p, DET.r[k], DET.b[k]);
        g.beginPath(); g.arc(sx(q[1]), sy(q[0]), DET.a[k] ? 3.5 : 2.5, 0, 2 * Math.PI);
        g.fillStyle = DET.a[k] ? '#ffffff' : 'rgba(200,210,225,0.55)'; g.fill();
      }
    }
    // The follower's contact: the measured range and bearing if recorded,
    // else the true target position whenever the sensor held it.
    if (BIG) g.beginPath();
    followers.forEach(function (v) {
      var c = CON[fr.i * NV + v], held = HELD[c];
      var p = pose(v, fr), q = null;
      // A modem report of the target arrived since the last frame: a pulse.
      if (REPORTS && REPORTS[fr.i * NV + v] > 0 && !BIG) {
        g.strokeStyle = 'rgba(250,204,21,0.8)'; g.lineWidth = 2;
        g.beginPath(); g.arc(sx(p[1]), sy(p[0]), Math.max(14, 1.5 * HULL_M * S.scale), 0, 2 * Math.PI); g.stroke();
      }
      if (MEAS) {
        var k = fr.i * NV + v;
        if (MEAS.r[k] === MEAS.r[k]) q = detectionPoint(p, MEAS.r[k], MEAS.b[k]);
      } else if (held) { var tp = pose(VS[v].target, fr); q = [tp[0], tp[1]]; }
      if (!q) return;
      var x = sx(q[1]), y = sy(q[0]);
      if (BIG) { g.moveTo(x + 3, y); g.arc(x, y, 3, 0, 2 * Math.PI); return; }
      g.strokeStyle = rgba(COLOR[v], 0.55); g.lineWidth = 1; g.setLineDash([2, 3]);
      g.beginPath(); g.moveTo(sx(p[1]), sy(p[0])); g.lineTo(x, y); g.stroke(); g.setLineDash([]);
      g.strokeStyle = '#ffffff'; g.lineWidth = 1.5;
      g.beginPath(); g.arc(x, y, Math.max(9, 0.8 * Math.max(20, HULL_M * S.scale)), 0, 2 * Math.PI); g.stroke();
    });
    if (BIG) { g.strokeStyle = 'rgba(255,255,255,0.45)'; g.lineWidth = 1; g.stroke(); }
  }
  function drawSlots(fr) {
    if (BIG) {
      g.beginPath();
      followers.forEach(function (v) {
        var p = pose(v, fr), s = slotOf(v, fr, p); if (!s) return;
        var x = sx(s[1]), y = sy(s[0]);
        g.moveTo(x, y - 3); g.lineTo(x + 3, y); g.lineTo(x, y + 3); g.lineTo(x - 3, y); g.closePath();
      });
      g.strokeStyle = 'rgba(214,226,240,0.5)'; g.lineWidth = 1; g.stroke();
      return;
    }
    followers.forEach(function (v) {
      var p = pose(v, fr), s = slotOf(v, fr, p); if (!s) return;
      var x = sx(s[1]), y = sy(s[0]), r = BIG ? 3 : 6;
      g.strokeStyle = COLOR[v]; g.lineWidth = 1.5;
      g.beginPath(); g.moveTo(x, y - r); g.lineTo(x + r, y); g.lineTo(x, y + r); g.lineTo(x - r, y); g.closePath(); g.stroke();
      if (!BIG) { g.beginPath(); g.moveTo(x - 2, y); g.lineTo(x + 2, y); g.moveTo(x, y - 2); g.lineTo(x, y + 2); g.stroke(); }
    });
  }
  // REMUS 100 is about 1.6 m long; never drawn smaller than a readable marker.
  var HULL_M = 1.6;
  function drawVehicles(fr) {
    var L = Math.max(BIG ? 7 : 20, HULL_M * S.scale), B = L * 0.36;
    if (BIG) {
      for (var u = 0; u < NV; u++) {
        var q = pose(u, fr); if (q[0] !== q[0]) continue;
        var cx = sx(q[1]), cy = sy(q[0]), c = Math.cos(q[2]), sn = Math.sin(q[2]);
        // Nose L/2 ahead, tail corners B/2 to each side: screen (east, -north).
        g.beginPath();
        g.moveTo(cx + sn * L / 2, cy - c * L / 2);
        g.lineTo(cx - sn * L / 2 + c * B / 2, cy + c * L / 2 + sn * B / 2);
        g.lineTo(cx - sn * L / 2 - c * B / 2, cy + c * L / 2 - sn * B / 2);
        g.closePath();
        g.fillStyle = COLOR[u]; g.fill();
      }
      return;
    }
    for (var v = 0; v < NV; v++) {
      var p = pose(v, fr); if (p[0] !== p[0]) continue;
      var x = sx(p[1]), y = sy(p[0]);
      g.save(); g.translate(x, y); g.rotate(p[2]);
      g.beginPath();
      g.moveTo(0, -L / 2);
      g.quadraticCurveTo(B / 2, -L / 4, B / 2, L / 4);
      g.lineTo(B / 4, L / 2); g.lineTo(-B / 4, L / 2); g.lineTo(-B / 2, L / 4);
      g.quadraticCurveTo(-B / 2, -L / 4, 0, -L / 2);
      g.closePath();
      g.fillStyle = COLOR[v]; g.fill();
      g.strokeStyle = '#0a1220'; g.lineWidth = 1; g.stroke();
      if (!BIG) { g.beginPath(); g.moveTo(0, -L / 2); g.lineTo(0, -L / 2 - 12); g.strokeStyle = rgba(COLOR[v], 0.9); g.lineWidth = 1.5; g.stroke(); }
      g.restore();
    }
    if (!el('show-labels').checked || NV > 40) return;
    // Names on each vehicle's port side, clear of its track and of a vehicle
    // ahead or astern of it.
    g.font = '12px system-ui, sans-serif';
    for (var w = 0; w < NV; w++) {
      var q = pose(w, fr); if (q[0] !== q[0]) continue;
      var a = q[2] - Math.PI / 2, d = L * 0.45 + 6;
      var dx = Math.sin(a) * d, dy = -Math.cos(a) * d;
      g.textAlign = dx > d * 0.4 ? 'left' : dx < -d * 0.4 ? 'right' : 'center';
      g.textBaseline = dy > d * 0.4 ? 'top' : dy < -d * 0.4 ? 'bottom' : 'middle';
      var zw = depthOf(w, fr);
      g.fillStyle = COLOR[w]; g.fillText(VS[w].name + (zw === zw ? ' ' + zw.toFixed(1) + ' m' : ''), sx(q[1]) + dx, sy(q[0]) + dy);
    }
  }
  function el(id) { return document.getElementById(id); }
  function render() {
    var fr = frameAt(S.t);
    if (S.follow >= 0) { var p = pose(S.follow, fr); if (p[0] === p[0]) { S.cx = p[0]; S.cy = p[1]; } }
    g.setTransform(DPR, 0, 0, DPR, 0, 0);
    g.fillStyle = 'rgb(' + BG.join(',') + ')'; g.fillRect(0, 0, W, H);
    drawGrid();
    drawObstacles();
    drawMissions();
    if (el('show-paths').checked) drawPaths(fr);
    if (el('show-fans').checked) drawFans(fr);
    if (el('show-wakes').checked) drawWakes(fr);
    drawSlots(fr);
    drawDetections(fr);
    drawVehicles(fr);
    drawSide(fr);
    drawScaleBar();
    hud(fr);
    plots.forEach(function (pl) { pl.cursor(S.t); });
    S.dirty = false;
  }
  function hud(fr) {
    var lines = ['t = ' + S.t.toFixed(2) + ' s  /  ' + T1.toFixed(2) + ' s'];
    if (followers.length && followers.length <= 6) followers.forEach(function (v) {
      var p = pose(v, fr), q = pose(VS[v].target, fr), s = slotOf(v, fr, p);
      var rng = Math.hypot(q[0] - p[0], q[1] - p[1]);
      var err = s ? Math.hypot(s[0] - p[0], s[1] - p[1]) : NaN;
      var dz = depthOf(v, fr) - depthOf(VS[v].target, fr);
      lines.push('<span style="color:' + COLOR[v] + '">' + esc(VS[v].name) + '</span>  range ' + rng.toFixed(2) + ' m · slot error ' + (err === err ? err.toFixed(2) + ' m' : '–') +
        (Z ? ' · depth ' + depthOf(v, fr).toFixed(1) + ' m (' + (dz >= 0 ? dz.toFixed(1) + ' m below' : (-dz).toFixed(1) + ' m above') + ' its target)' : '') + ' · ' + STATES[CON[fr.i * NV + v]]);
    });
    if (Z && missions.length && missions.length <= 3) missions.forEach(function (v) {
      lines.push('<span style="color:' + COLOR[v] + '">' + esc(VS[v].name) + '</span>  depth ' + depthOf(v, fr).toFixed(1) + ' m' + (BOTTOM ? ' · altitude ' + (depthOf(v, fr, BOTTOM) - depthOf(v, fr)).toFixed(1) + ' m' : ''));
    });
    el('hud').innerHTML = lines.join('<br>');
    el('time').textContent = 't = ' + S.t.toFixed(2) + ' s of ' + T1.toFixed(2) + ' s' + (D.stride > 1 ? ' (replay keeps every ' + D.stride + 'th recorded step)' : '');
    el('slider').value = String(S.t);
  }
  function esc(s) { return String(s).replace(/[&<>"]/g, function (c) { return { '&': '&amp;', '<': '&lt;', '>': '&gt;', '"': '&quot;' }[c]; }); }

  // ---------- side view (a run with depth) ----------
  // Looking north: east across, on the replay's own scale and pan, so each
  // vehicle sits below itself; depth down, over the run's whole range.
  var ZR = (function () {
    if (!Z) return null;
    var lo = 0, hi = -Infinity;
    [Z, BOTTOM].forEach(function (c) { if (c) for (var k = 0; k < c.length; k++) { var z = c[k]; if (z === z) { if (z < lo) lo = z; if (z > hi) hi = z; } } });
    if (!isFinite(hi) || hi - lo < 1) hi = lo + 1;
    return { lo: lo, hi: hi + 0.05 * (hi - lo) };
  })();
  function sideH() { return Z && el('show-side').checked ? Math.round(Math.min(170, Math.max(90, H * 0.26))) : 0; }
  // Depth to pixels: the run's whole depth range when zoomed out; once the
  // replay's own scale is finer, that scale (true proportions), centred on
  // the followed vehicle or on those in view.
  var SV = { top: 0, lo: 0, k: 1, equal: false };
  function sideScale(fr) {
    var top = H - sideH(), t0 = top + 18, px = H - 8 - t0, full = px / (ZR.hi - ZR.lo);
    SV.top = top; SV.equal = S.scale > full; SV.k = Math.max(full, S.scale); SV.lo = ZR.lo;
    if (!SV.equal) return;
    var sum = 0, n = 0;
    for (var v = 0; v < NV; v++) {
      if (S.follow >= 0 && v !== S.follow) continue;
      var p = pose(v, fr), z = depthOf(v, fr), x = sx(p[1]);
      if (z === z && x >= 0 && x < W) { sum += z; n++; }
    }
    var span = px / SV.k, mid = n ? sum / n : (ZR.lo + ZR.hi) / 2;
    SV.lo = Math.max(ZR.lo, Math.min(ZR.hi - span, mid - span / 2));
  }
  function sideY(z) { return SV.top + 18 + (z - SV.lo) * SV.k; }
  function drawSide(fr) {
    var sh = sideH();
    if (!sh) return;
    sideScale(fr);
    var top = SV.top, zhi = SV.lo + (H - 8 - top - 18) / SV.k;
    g.fillStyle = 'rgba(7,13,24,0.94)'; g.fillRect(0, top, W, sh);
    g.strokeStyle = '#2a3d5c'; g.lineWidth = 1; g.beginPath(); g.moveTo(0, top + 0.5); g.lineTo(W, top + 0.5); g.stroke();
    var st = niceStep((zhi - SV.lo) / 4);
    g.font = '10px system-ui, sans-serif'; g.textAlign = 'left'; g.textBaseline = 'middle';
    for (var z = Math.ceil(SV.lo / st) * st; z <= zhi; z += st) {
      var y = Math.round(sideY(z)) + 0.5;
      g.strokeStyle = z === 0 ? '#3b5a85' : '#15223a'; g.beginPath(); g.moveTo(0, y); g.lineTo(W, y); g.stroke();
      g.fillStyle = '#5f7290'; g.fillText((+z.toFixed(6)) + ' m', 4, y - 6);
    }
    g.fillStyle = '#7d8fa8'; g.font = '11px system-ui, sans-serif'; g.textBaseline = 'top';
    g.fillText('side view looking north: depth against east' + (SV.equal ? ' (true proportions)' : '') + (BOTTOM ? ', the seabed under each vehicle' : ''), 60, top + 3);
    g.save(); g.beginPath(); g.rect(0, top + 1, W, sh - 1); g.clip();
    var span = Math.max(1, Math.round(WAKE_S / FRAME_DT)), step = Math.max(1, Math.ceil(span / (BIG ? 8 : 60)));
    for (var v = 0; v < NV; v++) {
      var p = pose(v, fr), zv = depthOf(v, fr);
      if (p[0] !== p[0] || zv !== zv) continue;
      var x = sx(p[1]), yv = sideY(zv);
      // The wake, and the seabed along it.
      g.strokeStyle = WAKE[v]; g.lineWidth = 1.5; g.beginPath(); g.moveTo(x, yv);
      for (var i = fr.i; i >= Math.max(0, fr.i - span); i -= step) {
        var k = i * NV + v; if (Z[k] !== Z[k] || Y[k] !== Y[k]) break;
        g.lineTo(sx(Y[k]), sideY(Z[k]));
      }
      g.stroke();
      if (BOTTOM) {
        g.fillStyle = '#c8b28e';
        for (var m = fr.i; m >= Math.max(0, fr.i - span); m -= step) {
          var kb = m * NV + v; if (BOTTOM[kb] === BOTTOM[kb]) g.fillRect(sx(Y[kb]) - 1, sideY(BOTTOM[kb]) - 1, 2, 2);
        }
        var zb = depthOf(v, fr, BOTTOM);
        if (zb === zb) {
          g.setLineDash([2, 3]); g.strokeStyle = 'rgba(200,178,142,0.6)';
          g.beginPath(); g.moveTo(x, yv); g.lineTo(x, sideY(zb)); g.stroke(); g.setLineDash([]);
          g.fillStyle = '#c8b28e'; g.fillRect(x - 6, sideY(zb) - 1.5, 12, 3);
        }
      }
    }
    for (var u = 0; u < NV; u++) {
      var q = pose(u, fr), zu = depthOf(u, fr);
      if (q[0] !== q[0] || zu !== zu) continue;
      g.beginPath(); g.arc(sx(q[1]), sideY(zu), BIG ? 2 : 4.5, 0, 2 * Math.PI);
      g.fillStyle = COLOR[u]; g.fill();
    }
    g.restore();
  }

  // ---------- plots ----------
  function Plot(spec) {
    var box = document.createElement('div'); box.className = 'plot';
    box.innerHTML = '<h3><span>' + esc(spec.title) + ' <span class="val">(' + esc(spec.unit) + ')</span></span><span class="val"></span></h3>';
    var c = document.createElement('canvas'); box.appendChild(c);
    el('plots').appendChild(box);
    this.box = box; this.c = c; this.g = c.getContext('2d'); this.spec = spec; this.val = box.querySelector('h3 > .val');
    this.series = spec.series.map(function (s) { return { v: s.v, t: f32(s.t), y: f32(s.y) }; });
    // When the full span of the samples is over twice that of their 0.5 % to
    // 99.5 % quantiles, the axes show the quantiles, so a brief spike (the
    // appendix's first rudder command) does not flatten the rest; clipped
    // lines run along the edge and the title says so.
    var all = [], total = 0;
    this.series.forEach(function (s) { total += s.y.length; });
    var every = Math.max(1, Math.floor(total / 50000));
    this.series.forEach(function (s) { for (var i = 0; i < s.y.length; i += every) { var y = s.y[i]; if (y === y) all.push(y); } });
    all.sort(function (a, b) { return a - b; });
    var lo = Infinity, hi = -Infinity;
    if (all.length) {
      lo = all[Math.floor(0.005 * (all.length - 1))]; hi = all[Math.ceil(0.995 * (all.length - 1))];
      this.clipped = all[all.length - 1] - all[0] > 2 * (hi - lo);
      if (!this.clipped) { lo = all[0]; hi = all[all.length - 1]; }
    }
    spec.refs.forEach(function (r) { lo = Math.min(lo, r); hi = Math.max(hi, r); });
    if (this.clipped) box.querySelector('h3 > span').insertAdjacentHTML('beforeend', ' <span class="clip" title="a few samples lie outside the axes">clipped</span>');
    if (!isFinite(lo)) { lo = 0; hi = 1; }
    if (hi - lo < 1e-9) { lo -= 1; hi += 1; }
    var pad = (hi - lo) * 0.06; this.lo = lo - pad; this.hi = hi + pad;
    this.layer = document.createElement('canvas');
    var self = this, drag = false;
    function seek(ev) { var r = c.getBoundingClientRect(); setTime(self.tOf(ev.clientX - r.left)); }
    c.addEventListener('pointerdown', function (ev) { drag = true; c.setPointerCapture(ev.pointerId); seek(ev); });
    c.addEventListener('pointermove', function (ev) { if (drag) seek(ev); });
    c.addEventListener('pointerup', function () { drag = false; });
  }
  Plot.prototype.L = 46; Plot.prototype.R = 8; Plot.prototype.TOP = 6; Plot.prototype.BOT = 18;
  Plot.prototype.xOf = function (t) { return this.L + (t - T0) / Math.max(1e-9, T1 - T0) * (this.w - this.L - this.R); };
  Plot.prototype.tOf = function (x) { return T0 + (x - this.L) / Math.max(1, this.w - this.L - this.R) * (T1 - T0); };
  // A depth plot is drawn increasing downwards.
  Plot.prototype.yOf = function (y) { return this.TOP + (this.spec.down ? y - this.lo : this.hi - y) / (this.hi - this.lo) * (this.h - this.TOP - this.BOT); };
  Plot.prototype.resize = function () {
    var r = this.c.getBoundingClientRect();
    this.w = Math.max(1, r.width); this.h = Math.max(1, r.height);
    this.c.width = this.layer.width = Math.round(this.w * DPR);
    this.c.height = this.layer.height = Math.round(this.h * DPR);
    this.drawStatic();
  };
  // The data layer is drawn once per size; the cursor is drawn over a copy.
  Plot.prototype.drawStatic = function () {
    var q = this.layer.getContext('2d'), self = this;
    q.setTransform(DPR, 0, 0, DPR, 0, 0);
    q.clearRect(0, 0, this.w, this.h);
    q.font = '10px system-ui, sans-serif'; q.fillStyle = '#7d8fa8'; q.strokeStyle = '#1d2b42'; q.lineWidth = 1;
    var ys = niceStep((this.hi - this.lo) / 4);
    q.textAlign = 'right'; q.textBaseline = 'middle';
    for (var y = Math.ceil(this.lo / ys) * ys; y <= this.hi; y += ys) {
      var py = Math.round(this.yOf(y)) + 0.5;
      q.beginPath(); q.moveTo(this.L, py); q.lineTo(this.w - this.R, py); q.stroke();
      q.fillText(String(+y.toFixed(6)), this.L - 4, py);
    }
    var xs = niceStep((T1 - T0) / 5 || 1);
    q.textAlign = 'center'; q.textBaseline = 'top';
    for (var t = Math.ceil(T0 / xs) * xs; t <= T1; t += xs) q.fillText(String(+t.toFixed(3)) + (t + xs > T1 ? ' s' : ''), this.xOf(t), this.h - this.BOT + 4);
    q.setLineDash([4, 4]); q.strokeStyle = 'rgba(214,226,240,0.45)';
    this.spec.refs.forEach(function (r) { var py = self.yOf(r); q.beginPath(); q.moveTo(self.L, py); q.lineTo(self.w - self.R, py); q.stroke(); });
    q.setLineDash([]);
    var alpha = this.series.length > 50 ? 0.25 : 0.95;
    q.lineWidth = this.series.length > 50 ? 0.75 : 1.4;
    this.series.forEach(function (s) {
      q.strokeStyle = rgba(COLOR[s.v], alpha); q.beginPath();
      var on = false;
      for (var i = 0; i < s.y.length; i++) {
        if (s.y[i] !== s.y[i]) { on = false; continue; }
        var x = self.xOf(s.t[i]), y = self.yOf(Math.max(self.lo, Math.min(self.hi, s.y[i])));
        if (on) q.lineTo(x, y); else { q.moveTo(x, y); on = true; }
      }
      q.stroke();
    });
  };
  Plot.prototype.valueAt = function (s, t) {
    var lo = 0, hi = s.t.length - 1;
    if (hi < 0) return NaN;
    while (lo < hi) { var m = (lo + hi + 1) >> 1; if (s.t[m] <= t) lo = m; else hi = m - 1; }
    return s.y[lo];
  };
  Plot.prototype.cursor = function (t) {
    var q = this.g, self = this;
    q.setTransform(1, 0, 0, 1, 0, 0);
    q.clearRect(0, 0, this.c.width, this.c.height);
    q.drawImage(this.layer, 0, 0);
    q.setTransform(DPR, 0, 0, DPR, 0, 0);
    var x = Math.round(this.xOf(t)) + 0.5;
    q.strokeStyle = '#f5a524'; q.lineWidth = 1;
    q.beginPath(); q.moveTo(x, this.TOP); q.lineTo(x, this.h - this.BOT); q.stroke();
    var parts = [];
    if (this.series.length <= 6) this.series.forEach(function (s) {
      var y = self.valueAt(s, t); if (y !== y) return;
      q.beginPath(); q.arc(x, self.yOf(y), 3, 0, 2 * Math.PI); q.fillStyle = COLOR[s.v]; q.fill();
      parts.push('<span style="color:' + COLOR[s.v] + '">' + (+y.toFixed(2)) + '</span>');
    });
    this.val.innerHTML = parts.join(' · ');
  };

  // ---------- controls ----------
  function setTime(t) {
    S.t = Math.max(T0, Math.min(T1, t));
    S.dirty = true;
  }
  function setPlaying(on) {
    S.playing = on && NF > 1;
    if (S.playing && S.t >= T1) S.t = T0;
    S.last = null;
    el('play').innerHTML = S.playing ? '&#10074;&#10074; Pause' : '&#9654; Play';
  }
  var slider = el('slider');
  slider.min = String(T0); slider.max = String(T1); slider.step = String(FRAME_DT); slider.value = String(T0);
  slider.addEventListener('input', function () { setTime(+slider.value); });
  el('play').addEventListener('click', function () { setPlaying(!S.playing); });
  var speeds = [0.25, 0.5, 1, 2, 5, 10, 20, 50, 100];
  speeds.forEach(function (s) { var o = document.createElement('option'); o.value = String(s); o.textContent = s + '×'; el('speed').appendChild(o); });
  el('speed').value = '10'; S.speed = 10;
  el('speed').addEventListener('change', function () { S.speed = +el('speed').value; });
  var fsel = el('follow');
  [['-1', 'free (drag to pan)']].concat(VS.slice(0, 2000).map(function (v, i) { return [String(i), 'follow ' + v.name]; })).forEach(function (o) {
    var op = document.createElement('option'); op.value = o[0]; op.textContent = o[1]; fsel.appendChild(op);
  });
  fsel.addEventListener('change', function () { S.follow = +fsel.value; if (S.follow >= 0 && S.scale < 2) S.scale = 4; S.dirty = true; });
  el('fit').addEventListener('click', function () { S.follow = -1; fsel.value = '-1'; fit(); });
  ['show-fans', 'show-wakes', 'show-paths', 'show-labels', 'show-side'].forEach(function (id) { el(id).addEventListener('change', function () { S.dirty = true; }); });
  if (!Z) el('show-side-label').style.display = 'none';
  if (BIG) el('show-paths').checked = NV <= 400;

  var drag = null;
  cv.addEventListener('pointerdown', function (ev) { drag = { x: ev.clientX, y: ev.clientY }; cv.setPointerCapture(ev.pointerId); cv.classList.add('dragging'); });
  cv.addEventListener('pointermove', function (ev) {
    if (!drag) return;
    var dx = ev.clientX - drag.x, dy = ev.clientY - drag.y;
    if (S.follow >= 0 && Math.abs(dx) + Math.abs(dy) > 2) { S.follow = -1; fsel.value = '-1'; }
    S.cy -= dx / S.scale; S.cx += dy / S.scale; drag = { x: ev.clientX, y: ev.clientY }; S.dirty = true;
  });
  cv.addEventListener('pointerup', function () { drag = null; cv.classList.remove('dragging'); });
  cv.addEventListener('wheel', function (ev) {
    ev.preventDefault();
    var r = cv.getBoundingClientRect(), mx = ev.clientX - r.left, my = ev.clientY - r.top;
    var e = S.cy + (mx - W / 2) / S.scale, n = S.cx - (my - H / 2) / S.scale;
    S.scale = Math.max(1e-3, Math.min(500, S.scale * Math.exp(-ev.deltaY * 0.0015)));
    if (S.follow < 0) { S.cy = e - (mx - W / 2) / S.scale; S.cx = n + (my - H / 2) / S.scale; }
    S.dirty = true;
  }, { passive: false });
  cv.addEventListener('dblclick', function () { S.follow = -1; fsel.value = '-1'; fit(); });
  window.addEventListener('keydown', function (ev) {
    if (ev.target && ev.target.tagName === 'SELECT') return;
    if (ev.code === 'Space') { ev.preventDefault(); setPlaying(!S.playing); }
    else if (ev.code === 'ArrowRight') setTime(S.t + FRAME_DT * Math.max(1, S.speed));
    else if (ev.code === 'ArrowLeft') setTime(S.t - FRAME_DT * Math.max(1, S.speed));
  });
  window.addEventListener('resize', resize);

  // Playback runs on animation frames; a timer stands in when the browser
  // holds frames back (a busy or headless renderer), so play always moves.
  var TICKS = 0, LAST_TICK = 0;
  function advance(now) {
    if (S.playing) {
      if (S.last !== null) {
        setTime(S.t + (now - S.last) / 1000 * S.speed);
        if (S.t >= T1) setPlaying(false);
      }
      S.last = now;
    }
    if (S.dirty) render();
  }
  function tick() {
    TICKS++; LAST_TICK = performance.now();
    advance(LAST_TICK);
    requestAnimationFrame(tick);
  }
  setInterval(function () { if (performance.now() - LAST_TICK > 150) advance(performance.now()); }, 100);

  // ---------- legend and summary ----------
  function legend() {
    var h = '<h2>Vehicles</h2>';
    if (NV <= 40) VS.forEach(function (v, i) {
      var role = v.target === null || v.target === undefined ? 'mission' : 'follows ' + VS[v.target].name;
      h += '<span class="item" data-v="' + i + '"><span class="sw" style="background:' + COLOR[i] + '"></span>' + esc(v.name) + ' <span style="color:var(--dim)">' + esc(role) + '</span></span>';
    });
    else h += '<div>' + missions.length + ' mission vehicles, ' + followers.length + ' followers</div>';
    h += '<div class="key"><span><i style="border-top-style:dashed;border-color:' + LEADER + '"></i>mission track, waypoints</span>' +
      '<span><i style="border-color:#38bdf8"></i>wake (' + WAKE_S + ' s)</span><span>&#9671; slot</span><span>&#9711; contact</span>' +
      (DET ? '<span>&#8226; detections</span>' : '') + '<span>fan: sonar field of view</span>' +
      (OBST.length ? '<span><i style="border-color:#c8b28e;border-top-width:6px"></i>obstacles</span>' : '') + '</div>';
    el('legend').innerHTML = h;
    Array.prototype.forEach.call(el('legend').querySelectorAll('.item'), function (n) {
      n.addEventListener('click', function () { fsel.value = n.getAttribute('data-v'); fsel.dispatchEvent(new Event('change')); });
    });
  }
  function num(v, d) { return v === null || v === undefined ? '–' : (typeof v === 'number' ? (+v.toFixed(d === undefined ? 3 : d)).toString() : esc(v)); }
  function summary() {
    var s = D.summary || {}, h = '<h2>Summary</h2><table>';
    h += '<tr><th>scenario</th><td>' + esc(s.scenario || D.name) + '</td></tr>';
    h += '<tr><th>steps</th><td>' + num(s.steps, 0) + ' of ' + num(s.dt_s, 4) + ' s</td></tr>';
    h += '<tr><th>ended</th><td>t = ' + num(s.end_time_s, 3) + ' s (' + esc(s.stop_reason || '?') + ')</td></tr>';
    if (s.timing) h += '<tr><th>simulated</th><td>' + num(s.timing.real_time_factor, 0) + '× real time</td></tr>';
    (s.waypoints || []).slice(0, 20).forEach(function (w) {
      h += '<tr><th>' + esc(w.vehicle) + '</th><td>waypoints at ' + (w.reached_s || []).map(function (t) { return (+t.toFixed(1)) + ''; }).join(', ') + ' s</td></tr>';
    });
    var ob = s.obstacles;
    if (ob) {
      h += '<tr><th>obstacles</th><td>' + num(ob.count, 0) + ', ' + num((ob.collisions || []).length, 0) + ' collisions</td></tr>';
      var near = (ob.vehicles || []).reduce(function (m, v) { return !m || v.closest_clearance_m < m.closest_clearance_m ? v : m; }, null);
      if (near) h += '<tr><th>closest clearance</th><td>' + num(near.closest_clearance_m, 2) + ' m (' + esc(near.name) + ', t = ' + num(near.closest_at_s, 1) + ' s)</td></tr>';
    }
    h += '</table>';
    var fs = s.followers || [];
    if (fs.length && fs.length <= 3) {
      h += '<h2 style="margin-top:12px">Followers</h2><table class="followers"><tr><th></th>';
      fs.forEach(function (f) { var i = VS.findIndex(function (v) { return v.name === f.name; }); h += '<th style="color:' + (COLOR[i] || '#888') + '">' + esc(f.name) + '</th>'; });
      h += '</tr>';
      var rows = [
        ['target', function (f) { return esc(f.target); }],
        ['commanded range', function (f) { return num(f.range_cmd_m, 2) + ' m'; }],
        ['commanded bearing', function (f) { return num(f.bearing_cmd_deg, 1) + '°'; }],
        ['initial range, bearing', function (f) { return num(f.initial_range_m, 2) + ' m, ' + num(f.initial_bearing_deg, 1) + '°'; }],
        ['converged (±' + num(fs[0].converge_tol_m, 2) + ' m)', function (f) { return f.time_to_converge_s === null || f.time_to_converge_s === undefined ? 'never' : 't = ' + num(f.time_to_converge_s, 2) + ' s'; }],
        ['range after', function (f) { var a = f.after_convergence; return a ? num(a.range_min_m, 3) + ' – ' + num(a.range_max_m, 3) + ' m' : '–'; }],
        ['range RMS error', function (f) { var a = f.after_convergence; return a ? num(a.range_rms_error_m, 3) + ' m' : '–'; }],
        ['bearing RMS error', function (f) { var a = f.after_convergence; return a ? num(a.bearing_rms_error_deg, 2) + '°' : '–'; }],
        ['contact', function (f) { return num(100 * f.contact_fraction, 1) + ' % of steps'; }]
      ];
      rows.forEach(function (r) { h += '<tr><th>' + r[0] + '</th>'; fs.forEach(function (f) { h += '<td>' + r[1](f) + '</td>'; }); h += '</tr>'; });
      h += '</table>';
    } else if (fs.length) {
      h += '<h2 style="margin-top:12px">Followers</h2><table class="followers"><tr><th></th><th>cmd</th><th>converged</th><th>range RMS err</th><th>bearing RMS</th><th>contact</th></tr>';
      fs.slice(0, 100).forEach(function (f) {
        var a = f.after_convergence, i = VS.findIndex(function (v) { return v.name === f.name; });
        h += '<tr><td><span class="sw" style="display:inline-block;width:9px;height:9px;border-radius:2px;margin-right:5px;background:' + (COLOR[i] || '#888') + '"></span>' + esc(f.name) + '<br><span style="color:var(--dim)">→ ' + esc(f.target) + '</span></td>' +
          '<td class="num">' + num(f.range_cmd_m, 2) + ' m<br>' + num(f.bearing_cmd_deg, 1) + '°</td>' +
          '<td class="num">' + (f.time_to_converge_s === null || f.time_to_converge_s === undefined ? 'never' : num(f.time_to_converge_s, 1) + ' s') + '</td>' +
          '<td class="num">' + (a ? num(a.range_rms_error_m, 3) + ' m' : '–') + '</td>' +
          '<td class="num">' + (a ? num(a.bearing_rms_error_deg, 2) + '°' : '–') + '</td>' +
          '<td class="num">' + num(100 * f.contact_fraction, 1) + ' %</td></tr>';
      });
      if (fs.length > 100) h += '<tr><td colspan="6">… and ' + (fs.length - 100) + ' more in summary.json</td></tr>';
      h += '</table>';
    }
    el('summary').innerHTML = h;
    var sub = NV + ' vehicles · ' + num(T1 - T0, 1) + ' s recorded';
    if (D.stride > 1) sub += ' · replay thinned to every ' + D.stride + 'th recorded step';
    el('subtitle').textContent = sub;
  }

  // ---------- start ----------
  var plots = D.plots.filter(function (p) { return p.series.length > 0; }).map(function (p) { return new Plot(p); });
  legend(); summary();
  resize(); fit();
  var hash = {};
  location.hash.replace(/^#/, '').split('&').forEach(function (kv) { if (!kv) return; var p = kv.split('='); hash[decodeURIComponent(p[0])] = p.length > 1 ? decodeURIComponent(p[1]) : ''; });
  if (hash.t !== undefined) setTime(+hash.t);
  if (hash.follow !== undefined) { var fi = VS.findIndex(function (v) { return v.name === hash.follow; }); if (fi >= 0) { fsel.value = String(fi); S.follow = fi; } }
  if (hash.zoom !== undefined) S.scale *= +hash.zoom;
  render();
  var INIT_MS = performance.now() - INIT_START;
  requestAnimationFrame(tick);

  // ---------- self-test (report.html#selftest) ----------
  // Drives the page as a user would and writes what it saw into #selftest,
  // for a test in headless Chromium.
  function snapshot() { return g.getImageData(0, 0, cv.width, cv.height).data; }
  function vehiclesDrawn() {
    var fr = frameAt(S.t), n = 0, where = [], img = snapshot();
    var pixelAt = function (x, y) {
      var k = 4 * (Math.round(y * DPR) * cv.width + Math.round(x * DPR));
      return [img[k], img[k + 1], img[k + 2]];
    };
    for (var v = 0; v < NV; v++) {
      var p = pose(v, fr), x = sx(p[1]), y = sy(p[0]);
      if (x < 0 || y < 0 || x >= W || y >= H) continue;
      var c = pixelAt(x, y), want = parseColor(COLOR[v]);
      var d = Math.abs(c[0] - want[0]) + Math.abs(c[1] - want[1]) + Math.abs(c[2] - want[2]);
      if (d < 40) n++;
      where.push([Math.round(x), Math.round(y)]);
    }
    return { drawn: n, on_screen: where.length, at: where.slice(0, 4) };
  }
  // Vehicles found in their colours where the side view draws them.
  function sideDrawn() {
    var fr = frameAt(S.t), n = 0, img = snapshot(), top = H - sideH();
    sideScale(fr);
    for (var v = 0; v < NV; v++) {
      var p = pose(v, fr), x = sx(p[1]), y = sideY(depthOf(v, fr));
      if (x < 0 || x >= W || !(y >= top && y < H)) continue;
      var k = 4 * (Math.round(y * DPR) * cv.width + Math.round(x * DPR)), want = parseColor(COLOR[v]);
      if (Math.abs(img[k] - want[0]) + Math.abs(img[k + 1] - want[1]) + Math.abs(img[k + 2] - want[2]) < 40) n++;
    }
    return { drawn: n, height_px: sideH() };
  }
  function selftest() {
    var out = { vehicles: NV, frames: NF, t0: T0, t1: T1 };
    var wait = function (ms) { return new Promise(function (r) { setTimeout(r, ms); }); };
    return Promise.resolve().then(function () {
      setPlaying(false); S.follow = -1; fit(); setTime(T0); render();
      var a = snapshot();
      out.start = vehiclesDrawn();
      out.side = Z ? sideDrawn() : null;
      out.plots = plots.map(function (p) { return p.spec.id; });
      var mid = T0 + 0.5 * (T1 - T0);
      slider.value = String(mid);
      slider.dispatchEvent(new Event('input', { bubbles: true }));
      out.slider_value = +slider.value;
      out.t_after_slider = S.t;
      var r0 = performance.now();
      render();
      out.render_ms = performance.now() - r0;
      out.init_ms = INIT_MS;
      var b = snapshot(), changed = 0;
      for (var i = 0; i < a.length; i += 4) if (a[i] !== b[i] || a[i + 1] !== b[i + 1] || a[i + 2] !== b[i + 2]) changed++;
      out.pixels_changed = changed;
      out.pixels_total = a.length / 4;
      out.mid = vehiclesDrawn();
      var plotCanvas = plots.length ? plots[0].c : null;
      out.plot_cursor_x = plotCanvas ? Math.round(plots[0].xOf(S.t)) : null;
      out.t_before_play = S.t;
      el('play').click();
      out.playing = S.playing;
      // Play for at least 0.5 s and until a few animation frames moved the time.
      var t0 = S.t, tries = 0;
      var poll = function () {
        return wait(100).then(function () {
          tries++;
          if ((tries >= 5 && (S.t > t0 || !S.playing)) || tries >= 100) return null;
          return poll();
        });
      };
      var ticks0 = TICKS;
      return poll().then(function () { out.play_waits = tries; out.ticks_while_playing = TICKS - ticks0; });
    }).then(function () {
      out.t_after_play = S.t;
      if (S.playing) el('play').click();
      out.paused = !S.playing;
      out.errors = window.__shoalErrors.slice();
      return out;
    }).catch(function (e) {
      out.errors = window.__shoalErrors.slice().concat(['self-test threw: ' + e]);
      return out;
    }).then(function (o) {
      var pre = el('selftest'); pre.textContent = JSON.stringify(o); pre.setAttribute('data-done', '1');
    });
  }
  window.shoalSelfTest = selftest;
  if (hash.selftest !== undefined) setTimeout(selftest, 50);
})();
