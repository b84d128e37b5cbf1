// The page of `analyze --html`: hovering a region names its contact, arc length and share.
(function () {
  'use strict';
  const P = window.ChaingraspPicture;
  const data = JSON.parse(document.getElementById('analysis').textContent);
  const svg = document.querySelector('#picture svg');
  const tip = document.querySelector('[data-role=hover]');
  const view = document.querySelector('.view');
  if (!svg || !data.regions.length) return;
  const panels = P.panels(svg);
  const last = panels.length - 1;
  const fit = last >= 0 ? P.panelFit(panels[last], data.contacts) : null;
  if (!fit) return;
  svg.addEventListener('mousemove', (ev) => {
    const p = P.svgPoint(svg, ev.clientX, ev.clientY);
    const hit = p && P.panelAt(panels, p) === last
      ? P.regionAt(fit, data.regions, P.toModel(fit, p), 8) : null;
    document.querySelectorAll('#contacts tr.hovered').forEach((r) => r.classList.remove('hovered'));
    if (!hit) {
      tip.hidden = true;
      return;
    }
    const r = data.regions[hit.region];
    tip.textContent = P.regionText(r);
    P.placeTip(tip, view, ev.clientX, ev.clientY);
    const row = document.querySelector('#contacts tr[data-contact="' + r.contact + '"]');
    if (row) row.classList.add('hovered');
  });
  svg.addEventListener('mouseleave', () => {
    tip.hidden = true;
  });
})();
