// Reading chaingrasp's SVG picture back: where each panel puts the model's plane, so that a
// pointer over the picture can be turned into model coordinates. Shared by the `view` page and
// the self-contained page of `analyze --html`.
(function (global) {
  'use strict';

  // The panels of a picture, left to right (the last one shows the final grasp and regions).
  function panels(svg) {
    return Array.from(svg.querySelectorAll('g.panel'));
  }

  // The pointer's position in the SVG's own pixels.
  function svgPoint(svg, clientX, clientY) {
    const ctm = svg.getScreenCTM();
    if (!ctm) return null;
    const p = svg.createSVGPoint();
    p.x = clientX;
    p.y = clientY;
    const q = p.matrixTransform(ctm.inverse());
    return [q.x, q.y];
  }

  // The index of the panel whose frame holds the SVG point p, or -1.
  function panelAt(list, p) {
    for (let i = 0; i < list.length; i++) {
      const r = list[i].querySelector('rect');
      if (!r) continue;
      const x = +r.getAttribute('x'), y = +r.getAttribute('y');
      const w = +r.getAttribute('width'), h = +r.getAttribute('height');
      if (p[0] >= x && p[0] <= x + w && p[1] >= y && p[1] <= y + h) return i;
    }
    return -1;
  }

  // A panel's map from model coordinates (y up) to pixels (y down), px = bx + a x and
  // py = by - a y, fitted by least squares to its contact dots, drawn at the contacts' points
  // in order. null when the dots cannot fix it (fewer than two distinct points).
  function panelFit(panel, points) {
    const dots = Array.from(panel.querySelectorAll('g.contacts > circle'));
    if (dots.length !== points.length || dots.length < 2) return null;
    const px = dots.map((d) => [+d.getAttribute('cx'), +d.getAttribute('cy')]);
    const n = points.length;
    const mean = (f) => points.reduce((s, _, i) => s + f(i), 0) / n;
    const mx = mean((i) => points[i][0]), my = mean((i) => points[i][1]);
    const qx = mean((i) => px[i][0]), qy = mean((i) => px[i][1]);
    let num = 0, den = 0;
    for (let i = 0; i < n; i++) {
      const dx = points[i][0] - mx, dy = points[i][1] - my;
      num += dx * (px[i][0] - qx) - dy * (px[i][1] - qy);
      den += dx * dx + dy * dy;
    }
    if (!(den > 0) || !(num > 0)) return null;
    const a = num / den;
    return { a: a, bx: qx - a * mx, by: qy + a * my };
  }

  function toModel(fit, p) {
    return [(p[0] - fit.bx) / fit.a, (fit.by - p[1]) / fit.a];
  }

  function toPixel(fit, m) {
    return [fit.bx + fit.a * m[0], fit.by - fit.a * m[1]];
  }

  // The region under the pointer: {region, point} for the region point nearest m (model
  // coordinates) when it is within `reach` pixels, else null.
  function regionAt(fit, regions, m, reach) {
    let best = null;
    regions.forEach((r, k) => {
      r.points.forEach((q) => {
        const d = Math.hypot(q[0] - m[0], q[1] - m[1]) * fit.a;
        if (d <= reach && (!best || d < best.d)) best = { region: k, point: q, d: d };
      });
    });
    return best;
  }

  // "c2 on base: 3 points, arc length 0.00360, 0.94% of its body's boundary".
  function regionText(r) {
    const n = r.indices ? r.indices.length : r.points.length;
    return 'c' + (r.contact + 1) + ' on ' + r.body + ': ' + n + (n === 1 ? ' point' : ' points') +
      ', arc length ' + r.arc_length.toFixed(5) + ', ' +
      (100 * r.boundary_fraction).toFixed(2) + "% of its body's boundary" +
      (r.weakest ? ' (the weakest region)' : '');
  }

  // "weakest region: c2 on base, 3 points, arc length 0.00360 (0.94% of its body's
  // boundary)", the command line's words.
  // The summary's line for the weakest region `r` among the regions `all`; regions whose share
  // prints the same are named as a tie, as the command line does.
  function weakestText(r, all) {
    const n = r.indices ? r.indices.length : r.points.length;
    const share = (x) => (100 * x.boundary_fraction).toFixed(2);
    const tied = (all || [])
      .filter((o) => o.contact !== r.contact && share(o) === share(r))
      .map((o) => 'c' + (o.contact + 1));
    return 'weakest region: c' + (r.contact + 1) + ' on ' + r.body + ', ' + n +
      (n === 1 ? ' point' : ' points') + ', arc length ' + r.arc_length.toFixed(5) + ' (' +
      share(r) + "% of its body's boundary)" +
      (tied.length ? '; tied with ' + tied.join(', ') + ' at the same share' : '');
  }

  // Puts the tooltip `tip` beside the pointer inside `container`, on the side with room.
  function placeTip(tip, container, clientX, clientY) {
    const box = container.getBoundingClientRect();
    tip.hidden = false;
    const w = tip.offsetWidth;
    let x = clientX - box.left + 14;
    if (clientX + 14 + w > document.documentElement.clientWidth) x = clientX - box.left - 14 - w;
    tip.style.left = Math.max(0, x) + 'px';
    tip.style.top = clientY - box.top + 14 + 'px';
  }

  global.ChaingraspPicture = {
    weakestText: weakestText,
    placeTip: placeTip,
    panels: panels,
    svgPoint: svgPoint,
    panelAt: panelAt,
    panelFit: panelFit,
    toModel: toModel,
    toPixel: toPixel,
    regionAt: regionAt,
    regionText: regionText,
  };
})(window);
