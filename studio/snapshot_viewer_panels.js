// The GoS Studio HTML snapshot viewer, part 3 of 3: the goal parts, influence, plots, tooltip,
// controls, keys and URL fragment (the rest of section 5), and section 6, the start: decode the
// images, draw, report ready (and the #selftest hook).
// (snapshot_embed.cmake puts the visual style, snapshot_viewer_data.js, snapshot_viewer.js and
// snapshot_viewer_panels.js, in that order, into one strict-mode closure: each file holds
// declarations that the others use, and nothing reaches the page's globals.)

  // ---- Goal parts: per part and view, what holds it after each block.
  function fillGoalParts() {
    const table = document.getElementById('goal-parts');
    const step = steps[state.step];
    table.replaceChildren();
    if (step.goal_parts.length === 0) {
      const row = element('tr');
      row.append(element('td', '', trace.goal_parts.length ? 'no goal parts in this step'
                                                           : 'the task names no goal parts in this build'));
      table.append(row);
      return;
    }
    const blocks = blockCount(step);
    const header = element('tr');
    header.append(element('th', '', 'goal part'), element('th', '', 'view'));
    for (let k = 0; k <= blocks; ++k) {
      const view = step.views.find((v) => v.blocks.length >= k);
      header.append(element('th', '', k === 0 ? 'in' : GOS_STYLE.blockLetters[view.blocks[k - 1].kind] + k));
    }
    header.append(element('th', '', 'summary'));
    table.append(header);
    for (const track of step.goal_parts) {
      const row = element('tr');
      row.append(element('td', '', track.part), element('td', '', track.camera));
      for (let k = 0; k <= blocks; ++k) {
        const cell = track.blocks[Math.min(k, track.blocks.length - 1)];
        const text = cell.state === 'not seen' ? '-'
            : cell.state === 'pruned' ? 'pruned' : 't' + cell.token + (cell.with.length ? '+' + cell.with.length : '');
        const td = element('td', cell.state.replace(/ /g, '-'), text);
        td.title = cell.state + (cell.with.length ? ': with ' + cell.with.join(', ') : '') +
            (cell.state === 'pruned' ? ' in block ' + cell.pruned_in_block + ' (score ' + cell.score.toFixed(3) + ')' : '');
        if (k === state.block) td.style.fontWeight = 'bold';
        row.append(td);
      }
      row.append(element('td', 'summary', track.summary));
      table.append(row);
    }
  }

  // ---- Influence (gos influence): a bar per segment (target shift when removed), a second bar
  // for a pruned one (target shift when forced back in), the pruned ones with a high influence.
  function describeShifts(s) {
    const kept = s.kept_target_shift_mm;
    return 'removed ' + s.target_shift_mm.toFixed(0) + ' mm' +
        (kept === null || kept === undefined ? '' : ', kept ' + kept.toFixed(0) + ' mm');
  }
  function fillInfluence() {
    const box = document.getElementById('influence');
    const influence = steps[state.step].influence;
    box.replaceChildren();
    if (!influence) {
      box.append(element('p', '', 'not computed for this step (gos influence --trace FILE --out FILE, ' +
                                  'then gos snapshot --influence FILE)'));
      return;
    }
    const list = element('p', influence.influential_pruned.length ? 'bad' : '',
        influence.influential_pruned.length
            ? 'pruned but influential: ' + influence.influential_pruned.map((s) => s.camera + ' ' +
                  (s.name || '#' + s.segment) + ' (' + describeShifts(s) + ', pruned in block ' +
                  s.pruned_in_block + ')').join('; ')
            : 'no pruned segment moved the target by 20 mm or more');
    list.id = 'influential-pruned';
    box.append(list);
    const maxShift = Math.max(1, ...influence.segments.map((s) =>
        Math.max(s.target_shift_mm, s.kept_target_shift_mm || 0)));
    const byView = new Map();
    for (const segment of influence.segments) {
      if (!byView.has(segment.camera)) byView.set(segment.camera, []);
      byView.get(segment.camera).push(segment);
    }
    for (const [camera, segments] of byView) {
      const view = element('div', 'influence-view');
      view.append(element('h3', '', camera));
      for (const segment of segments) {
        const row = element('div', 'influence-row' + (segment.pruned_in_block > 0 ? ' pruned' : ''));
        row.append(element('span', 'names', (segment.name || '#' + segment.segment) +
                                               (segment.pruned_in_block > 0 ? ' (pruned b' + segment.pruned_in_block + ')' : '')));
        const bar = element('span', 'bar');
        bar.style.width = (120 * segment.target_shift_mm / maxShift).toFixed(1) + 'px';
        bar.title = 'removed: heatmap change ' + segment.heatmap_change.toFixed(3);
        const bars = element('span', 'bars');
        bars.append(bar);
        const kept = segment.kept_target_shift_mm;
        if (kept !== null && kept !== undefined) {
          const keptBar = element('span', 'bar kept');
          keptBar.style.width = (120 * kept / maxShift).toFixed(1) + 'px';
          keptBar.title = 'forced back in: target shift ' + kept.toFixed(0) + ' mm';
          bars.append(keptBar);
        }
        row.append(bars, element('span', 'value', describeShifts(segment)));
        view.append(row);
      }
      box.append(view);
    }
  }

  // ---- Plots across steps: small inline SVG charts.
  function chart(id, title, series, options) {
    const width = 300;
    const height = 90;
    const box = element('figure', 'plot');
    box.id = id;
    box.append(element('h3', '', title));
    const svg = svgElement('svg', {width, height, role: 'img', 'aria-label': title});
    const count = Math.max(1, ...series.map((s) => s.values.length));
    const max = Math.max(1e-9, options.max || 0, ...series.flatMap((s) => s.values));
    const x = (i) => 24 + (count <= 1 ? 0 : i * (width - 30) / (count - 1));
    const y = (v) => height - 14 - v / max * (height - 24);
    svg.append(svgElement('line', {x1: 24, y1: height - 14, x2: width - 4, y2: height - 14, stroke: '#999'}));
    const label = svgElement('text', {x: 2, y: 12, 'font-size': 10, fill: '#555'});
    label.textContent = max.toFixed(max >= 10 ? 0 : 2);
    svg.append(label);
    series.forEach((s) => {
      const points = s.values.map((v, i) => x(i).toFixed(1) + ',' + y(v).toFixed(1)).join(' ');
      svg.append(svgElement('polyline', {points, fill: 'none', stroke: s.colour, 'stroke-width': 1.5}));
      s.values.forEach((v, i) => {
        svg.append(svgElement('circle', {cx: x(i), cy: y(v), r: i === options.current ? 3.5 : 1.8, fill: s.colour}));
      });
    });
    if (options.marker >= 0) {
      svg.append(svgElement('line', {x1: x(options.marker), y1: 4, x2: x(options.marker), y2: height - 14,
                                     stroke: cssColour(GOS_STYLE.warningColour), 'stroke-dasharray': '3,2'}));
    }
    const legend = svgElement('text', {x: 26, y: height - 2, 'font-size': 10, fill: '#555'});
    legend.textContent = series.map((s) => s.name).join(', ') + (options.note ? '  ' + options.note : '');
    svg.append(legend);
    box.append(svg);
    return box;
  }

  const SERIES_COLOURS = ['#2f6db5', '#b3261e', '#1b7a2f', '#9a6200', '#7b3fb5', '#00838f'];
  function fillPlots() {
    const box = document.getElementById('plots');
    const plots = [];
    const episodes = panes.map((pane) => pane.episode);
    // Target error to the reference, per step (the first failing step marked).
    plots.push(chart('plot-error', 'target error to the reference, mm, per step',
        episodes.map((episode, i) => ({
          name: (episodes.length > 1 ? (i ? 'B' : 'A') : 'error'),
          colour: SERIES_COLOURS[i],
          values: episode.steps.map((s) => s.result && s.result.reference && s.model !== 'expert' ? s.result.translation_error_mm : 0),
        })), {current: state.step, marker: trace.first_failing_step}));
    // Tokens per block of this step, per view.
    const step = steps[state.step];
    plots.push(chart('plot-tokens', 'tokens per block, this step (block 0: segments)',
        step.views.map((view, i) => ({
          name: view.camera, colour: SERIES_COLOURS[i % SERIES_COLOURS.length],
          values: Array.from({length: view.blocks.length + 1},
                             (_, k) => k === 0 ? view.segments.length : view.blocks[k - 1].tokens.length),
        })), {current: state.block, marker: -1}));
    // Goal-attention spread after the last block: the largest share and the mean, per step.
    const spread = (reduce) => steps.map((s) => {
      const values = s.views.filter((v) => v.blocks.length > 0).map((v) =>
          reduce(v.blocks[v.blocks.length - 1].tokens.map((t) => t.goal_attention)));
      return values.length ? values.reduce((a, b) => a + b, 0) / values.length : 0;
    });
    plots.push(chart('plot-attention', 'goal attention after the last block (mean over views)',
        [{name: 'top token', colour: SERIES_COLOURS[0], values: spread((a) => Math.max(0, ...a))},
         {name: 'mean token', colour: SERIES_COLOURS[2], values: spread((a) => a.length ? a.reduce((x, y) => x + y, 0) / a.length : 0)}],
        {current: state.step, marker: -1, max: 1}));
    // The goal parts' influence (gos influence): the largest target shift of a goal-part segment.
    if (steps.some((s) => s.influence)) {
      plots.push(chart('plot-influence', 'goal parts\' influence: largest target shift, mm',
          trace.goal_parts.map((part, i) => ({
            name: part, colour: SERIES_COLOURS[i % SERIES_COLOURS.length],
            values: steps.map((s) => !s.influence ? 0 : Math.max(0, ...s.influence.segments
                .filter((g) => g.name === part || g.name.startsWith(part + '/')).map((g) => g.target_shift_mm))),
          })), {current: state.step, marker: -1}));
    }
    box.replaceChildren(...plots);
  }

  // ---- Tooltip: the segment under the pointer, its token, the members and merge weights.
  const tooltip = document.getElementById('tooltip');

  function tooltipText(view, groups, segment) {
    const lines = [segmentName(view, segment) + ' (segment ' + segment + ', ' +
                   view.segments[segment].area_px + ' px)'];
    const token = groups.tokenOfSegment[segment];
    if (token >= 0) {
      const members = groups.tokenMembers[token];
      lines.push('token ' + token + ' of ' + groups.tokenMembers.length +
                 (members.length > 1 ? ', with ' + (members.length - 1) + ' more segment' +
                  (members.length > 2 ? 's' : '') : ''));
      if (members.length > 1) {
        lines.push('members: ' + members.map((s) => segmentName(view, s)).join(', '));
      }
      lines.push(groups.block === 0 ? 'goal attention: not yet (before block 1)'
                                    : 'goal attention ' + groups.tokenAttention[token].toFixed(4));
      const block = groups.block > 0 ? view.blocks[groups.block - 1] : null;
      const group = block ? block.groups.find((g) => g.token === token) : null;
      if (group) {
        const previous = groups.block > 1 ? view.blocks[groups.block - 2].tokens : null;
        lines.push('merged in this block, weights: ' + group.inputs.map((input, i) => {
          const inputMembers = previous ? previous[input].members : [input];
          return group.weights[i].toFixed(2) + ' ' + inputMembers.map((s) => segmentName(view, s)).join('+');
        }).join('; '));
      }
    } else {
      lines.push('pruned in block ' + groups.prunedInBlock[segment] + ' (score ' +
                 groups.prunedScore[segment].toFixed(4) + ')');
    }
    return lines.join('\n');
  }

  function showTooltip(pane, viewIndex, canvas, event) {
    const paneIndex = Math.min(state.step, pane.episode.steps.length - 1);
    const view = pane.episode.steps[paneIndex].views[viewIndex];
    const data = pane.decoded[paneIndex][viewIndex];
    const rect = canvas.getBoundingClientRect();
    const x = Math.floor((event.clientX - rect.left) / rect.width * view.width);
    const y = Math.floor((event.clientY - rect.top) / rect.height * view.height);
    if (!data.labels || x < 0 || y < 0 || x >= view.width || y >= view.height) {
      hideTooltip();
      return;
    }
    const segment = data.labels[y * view.width + x];
    if (segment < 0) {
      hideTooltip();
      return;
    }
    tooltip.textContent = tooltipText(view, pane.panels[viewIndex].groups, segment);
    tooltip.hidden = false;
    tooltip.style.left = (event.clientX + 14) + 'px';
    tooltip.style.top = (event.clientY + 14) + 'px';
  }

  function hideTooltip() {
    tooltip.hidden = true;
  }

  // ---- Controls, keys and the URL fragment (#step=S&block=K|last&overlay=groups|heatmap|rgb).
  // Left and Right move the block; past either end they continue into the step before or
  // after, so step and block are one time cursor.
  function moveBlock(delta) {
    const blocks = blockCount(steps[state.step]);
    const block = state.block + delta;
    if (block < 0 && state.step > 0) return {step: state.step - 1, block: Number.MAX_SAFE_INTEGER};
    if (block > blocks && state.step + 1 < steps.length) return {step: state.step + 1, block: 0};
    return {block};
  }

  function connectControls() {
    document.getElementById('step-slider').addEventListener('input', (event) => {
      setState({step: Number(event.target.value)});
    });
    document.getElementById('block-slider').addEventListener('input', (event) => {
      setState({block: Number(event.target.value)});
    });
    for (const input of document.querySelectorAll('input[name=overlay]')) {
      input.addEventListener('change', () => setState({overlay: input.value}));
    }
    // In the capture phase on the window, before a focused slider or radio button sees the
    // key: the keys do what the page says wherever the focus is.
    window.addEventListener('keydown', (event) => {
      if (event.altKey || event.ctrlKey || event.metaKey) return;
      const moves = {
        ArrowLeft: () => moveBlock(-1),
        ArrowRight: () => moveBlock(1),
        ArrowUp: () => ({step: state.step - 1}),
        ArrowDown: () => ({step: state.step + 1}),
        h: () => ({overlay: state.overlay === 'heatmap' ? 'groups' : 'heatmap'}),
        H: () => ({overlay: state.overlay === 'heatmap' ? 'groups' : 'heatmap'}),
      };
      const change = moves[event.key];
      if (!change) return;
      event.preventDefault();
      event.stopPropagation();
      setState(change());
    }, {capture: true});
    window.addEventListener('hashchange', () => setState(parseFragment()));
  }

  // Without a block in the fragment the page opens at the last block (what the action used).
  function parseFragment() {
    const parameters = new URLSearchParams(location.hash.slice(1));
    const changes = {block: Number.MAX_SAFE_INTEGER};
    if (parameters.has('step')) changes.step = Number(parameters.get('step')) || 0;
    if (parameters.has('overlay')) changes.overlay = parameters.get('overlay');
    if (parameters.has('block')) {
      const block = parameters.get('block');
      changes.block = block === 'last' ? Number.MAX_SAFE_INTEGER : Number(block) || 0;
    }
    return changes;
  }

  // Per canvas of the first pane, FNV-1a of what it shows (read back from the canvas, RGB).
  function canvasChecksums() {
    return panes[0].panels.map((panel) => {
      const canvas = panel.canvas;
      return fnv1a(canvas.getContext('2d', {willReadFrequently: true}).getImageData(0, 0, canvas.width, canvas.height).data, 4);
    });
  }

  // ------------------------------------------------------------------------------------------
  // 6. Start

  function decodeView(view) {
    const pixels = view.width * view.height;
    const data = {
      rgb: null,
      labels: view.labels.length > 0 ? decodeRunLength(view.labels, pixels) : null,
      heatmap: view.heatmap_size > 0 && view.heatmap_u8 ? decodeBase64(view.heatmap_u8) : null,
    };
    if (!view.rgb_png) return Promise.resolve(data);
    const image = new Image();
    image.src = 'data:image/png;base64,' + view.rgb_png;
    return image.decode().then(() => {
      const canvas = document.createElement('canvas');
      canvas.width = view.width;
      canvas.height = view.height;
      const context = canvas.getContext('2d', {willReadFrequently: true});
      context.drawImage(image, 0, 0, view.width, view.height);
      data.rgb = context.getImageData(0, 0, view.width, view.height).data;
      return data;
    });
  }

  // #selftest: after the first draw, press Right once (on the focused block slider, which the
  // keys must not leave to the slider) and hover the first labelled pixel of the first view;
  // the results go into #gos-status for the suite to read from the DOM.
  function selfTest() {
    const before = {block: state.block, checksum: canvasChecksums().join(',')};
    const slider = document.getElementById('block-slider');
    slider.focus();
    slider.dispatchEvent(new KeyboardEvent('keydown', {key: 'ArrowRight', bubbles: true}));
    statusElement.dataset.blockBefore = String(before.block);
    statusElement.dataset.checksumBefore = before.checksum;
    statusElement.dataset.blockAfter = String(state.block);
    statusElement.dataset.checksumAfter = canvasChecksums().join(',');
    // What the suite compares with GroupsAfterBlock, TokenLineage and TokenColour.
    const panels = panes[0].panels;
    statusElement.dataset.groups =
        panels.map((panel) => Array.from(panel.groups.tokenOfSegment).join(',')).join(';');
    statusElement.dataset.lineage =
        panels.map((panel) => panel.groups.tokenLineage.join(',')).join(';');
    statusElement.dataset.palette =
        Array.from({length: 40}, (_, token) => tokenColour(token).join(',')).join(';');
    statusElement.dataset.fragmentAfter = location.hash;
    const view = steps[state.step].views[0];
    const labels = panes[0].decoded[state.step][0].labels;
    const pixel = labels ? labels.findIndex((label) => label >= 0) : -1;
    if (pixel >= 0) {
      const canvas = panels[0].canvas;
      const rect = canvas.getBoundingClientRect();
      const x = pixel % view.width;
      const y = Math.floor(pixel / view.width);
      canvas.dispatchEvent(new MouseEvent('mousemove', {
        bubbles: true,
        clientX: rect.left + (x + 0.5) * rect.width / view.width,
        clientY: rect.top + (y + 0.5) * rect.height / view.height,
      }));
      statusElement.dataset.hoverSegment = String(labels[pixel]);
    }
  }

  function start() {
    if (!steps || steps.length === 0) throw new Error('the trace has no steps');
    fillSummary();
    buildPanes();
    fillStepsTable();
    connectControls();
    const decodeEpisode = (episode) =>
        Promise.all(episode.steps.map((step) => Promise.all(step.views.map(decodeView))));
    return Promise.all(panes.map((pane) => decodeEpisode(pane.episode)))
        .then((decodedPanes) => {
          decodedPanes.forEach((decoded, i) => { panes[i].decoded = decoded; });
          const parameters = new URLSearchParams(location.hash.slice(1));
          setState(parseFragment());
          if (statusElement.dataset.state === 'error') return;
          statusElement.dataset.checksum = canvasChecksums().join(',');
          statusElement.dataset.block = String(state.block);
          // #dumpcanvas=V: the first pane's canvas V as a PNG data URL (the suite compares it).
          if (parameters.has('dumpcanvas')) {
            statusElement.dataset.canvas =
                panes[0].panels[Number(parameters.get('dumpcanvas')) || 0].canvas.toDataURL('image/png');
          }
          if (parameters.has('selftest')) selfTest();
          if (statusElement.dataset.state !== 'error') statusElement.dataset.state = 'ready';
        });
  }

  try {
    start().catch((error) => reportError(String(error && error.stack || error)));
  } catch (error) {
    reportError(String(error && error.stack || error));
  }
