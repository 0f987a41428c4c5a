// The GoS Studio HTML snapshot viewer: draws a trace's views block by block in the browser.
// Reads only the JSON in <script id="trace"> (studio/snapshot.cc, SnapshotTraceJson). Every
// text from the trace reaches the page through textContent or an attribute, never as markup.
//
// Sections:
//   1. Errors        - any error is written into #gos-errors and #gos-status (the suite's check)
//   2. Palette       - the token colours (studio/overlay.cc, TokenColour)
//   3. Trace data    - run-length labels, base64, groups after block k (GroupsAfterBlock)
//   4. Drawing       - groups, heatmap and image overlays into each view's canvas
//   5. Page          - summary, view grid, legends, tooltip, controls, keys, URL fragment
//   6. Start         - decode the images, draw, report ready (and the #selftest hook)
'use strict';

(function () {
  // ------------------------------------------------------------------------------------------
  // 1. Errors

  const statusElement = document.getElementById('gos-status');

  function reportError(text) {
    const box = document.getElementById('gos-errors');
    box.hidden = false;
    box.textContent += 'snapshot error: ' + text + '\n';
    statusElement.dataset.state = 'error';
  }
  window.addEventListener('error', (event) => {
    reportError(event.message + ' (' + event.filename + ':' + event.lineno + ')');
  });
  window.addEventListener('unhandledrejection', (event) => {
    reportError('unhandled rejection: ' + String(event.reason && event.reason.stack || event.reason));
  });

  // ------------------------------------------------------------------------------------------
  // 2. Palette

  // TokenColour in studio/overlay.cc, the same numbers: tokens 0..19 take the table, token
  // n >= 20 walks the hue circle by the golden ratio, a pruned token (-1) is grey.
  const TOKEN_PALETTE = [
    [230, 25, 75], [60, 180, 75], [255, 225, 25], [67, 99, 216], [245, 130, 49],
    [145, 30, 180], [66, 212, 244], [240, 50, 230], [191, 239, 69], [250, 190, 212],
    [70, 153, 144], [220, 190, 255], [154, 99, 36], [255, 250, 200], [128, 0, 0],
    [170, 255, 195], [128, 128, 0], [255, 216, 177], [0, 0, 117], [0, 100, 0],
  ];
  function tokenColour(token) {
    if (token < 0) return [128, 128, 128];
    if (token < TOKEN_PALETTE.length) return TOKEN_PALETTE[token];
    const h = (0.1 + (token - 20) * 0.6180339887498949) % 1.0;
    const s = 0.65;
    const v = 0.95;
    const i = Math.floor(h * 6);
    const f = h * 6 - i;
    const p = v * (1 - s);
    const q = v * (1 - s * f);
    const t = v * (1 - s * (1 - f));
    const rgb = [[v, t, p], [q, v, p], [p, v, t], [p, q, v], [t, p, v], [v, p, q]][i % 6];
    return rgb.map((x) => Math.floor(x * 255 + 0.5));
  }
  function cssColour(rgb) {
    return 'rgb(' + rgb[0] + ',' + rgb[1] + ',' + rgb[2] + ')';
  }

  // ------------------------------------------------------------------------------------------
  // 3. Trace data

  // [value, count, value, count, ...] -> Int32Array[pixels]; pixels not covered stay -1.
  function decodeRunLength(runs, pixels) {
    const labels = new Int32Array(pixels).fill(-1);
    let at = 0;
    for (let i = 0; i + 1 < runs.length && at < pixels; i += 2) {
      const end = Math.min(pixels, at + runs[i + 1]);
      labels.fill(runs[i], at, end);
      at = end;
    }
    return labels;
  }

  function decodeBase64(text) {
    const binary = atob(text);
    const bytes = new Uint8Array(binary.length);
    for (let i = 0; i < binary.length; ++i) bytes[i] = binary.charCodeAt(i);
    return bytes;
  }

  // Which token holds each segment after block k (0: before the first block, every segment
  // its own token; view.blocks.length: after the last). Mirrors GroupsAfterBlock in
  // studio/overlay.h: tokenOfSegment[s] is the index of the alive token holding s or -1 when
  // pruned, prunedInBlock[s] the 1-based block that pruned it (0 if alive), tokenAttention[t]
  // the goal attention of alive token t after block k (0 at k = 0).
  function groupsAfterBlock(view, block) {
    const segments = view.segments.length;
    const tokenOfSegment = new Int32Array(segments).fill(-1);
    const prunedInBlock = new Int32Array(segments);
    const prunedScore = new Float64Array(segments);
    let tokenMembers;
    let tokenAttention;
    if (block === 0) {
      tokenMembers = view.segments.map((segment, index) => [index]);
      tokenAttention = view.segments.map(() => 0);
    } else {
      const tokens = view.blocks[block - 1].tokens;
      tokenMembers = tokens.map((token) => token.members);
      tokenAttention = tokens.map((token) => token.goal_attention);
    }
    tokenMembers.forEach((members, token) => {
      for (const segment of members) {
        if (segment >= 0 && segment < segments) tokenOfSegment[segment] = token;
      }
    });
    for (let b = 0; b < block; ++b) {
      for (const pruned of view.blocks[b].pruned) {
        for (const segment of pruned.members) {
          if (segment >= 0 && segment < segments) {
            prunedInBlock[segment] = b + 1;
            prunedScore[segment] = pruned.score;
          }
        }
      }
    }
    return {block, tokenOfSegment, prunedInBlock, prunedScore, tokenMembers, tokenAttention};
  }

  function segmentName(view, segment) {
    const name = view.segments[segment].name;
    return name === '' ? 'segment ' + segment : name;
  }

  // ------------------------------------------------------------------------------------------
  // 4. Drawing

  // Canvas pixels per image pixel: a 96 px view is drawn 288 px wide.
  function viewScale(view) {
    return Math.max(1, Math.round(288 / Math.max(view.width, view.height)));
  }

  // The overlays are DrawView's (studio/overlay.cc) step for step, in the same integer
  // arithmetic, so that the groups overlay is the same pixels as a `gos record` frame's view
  // (the suite compares them); the heatmap differs only by its 8-bit quantisation.
  const BLEND_TOKEN_PERCENT = 55;
  const HATCH_PERIOD_PX = 5;
  const MARKER_COLOUR = [0, 255, 255];
  const MARKER_OUTLINE = [0, 0, 0];
  const HEAT_STOPS = [[0, 0, 4], [87, 16, 110], [188, 55, 84], [249, 142, 9], [252, 255, 164]];

  function mix(over, under, overPercent) {
    return Math.floor((over * overPercent + under * (100 - overPercent) + 50) / 100);
  }

  // The image under every overlay, scaled up: RGB (3 bytes a pixel), black without an image.
  function upscaledBase(view, data, scale) {
    const outWidth = view.width * scale;
    const outHeight = view.height * scale;
    const out = new Uint8ClampedArray(outWidth * outHeight * 3);
    if (!data.rgb) return out;
    for (let y = 0; y < outHeight; ++y) {
      const row = Math.floor(y / scale) * view.width;
      for (let x = 0; x < outWidth; ++x) {
        const source = (row + Math.floor(x / scale)) * 4;
        const target = (y * outWidth + x) * 3;
        out[target] = data.rgb[source];
        out[target + 1] = data.rgb[source + 1];
        out[target + 2] = data.rgb[source + 2];
      }
    }
    return out;
  }

  function drawGroups(out, view, data, groups, scale) {
    const labels = data.labels;
    if (!labels) return;
    const outWidth = view.width * scale;
    const outHeight = view.height * scale;
    const labelAt = (x, y) => labels[Math.floor(y / scale) * view.width + Math.floor(x / scale)];
    for (let y = 0; y < outHeight; ++y) {
      for (let x = 0; x < outWidth; ++x) {
        const label = labelAt(x, y);
        const pixel = (y * outWidth + x) * 3;
        if (label >= 0 && groups.tokenOfSegment[label] >= 0) {
          const colour = tokenColour(groups.tokenOfSegment[label]);
          for (let c = 0; c < 3; ++c) {
            out[pixel + c] = mix(colour[c], out[pixel + c], BLEND_TOKEN_PERCENT);
          }
        } else if (label >= 0 && groups.prunedInBlock[label] > 0) {
          // Greyed (luma, lifted towards mid grey) and hatched with darker diagonals.
          const luma = Math.floor(
              (out[pixel] * 299 + out[pixel + 1] * 587 + out[pixel + 2] * 114 + 500) / 1000);
          let grey = Math.floor((luma + 128) / 2);
          if ((x + y) % HATCH_PERIOD_PX === 0) grey = Math.floor(grey / 2);
          out[pixel] = out[pixel + 1] = out[pixel + 2] = grey;
        }
        // A 1-px border on the last pixel of a segment before the label changes (right, down).
        const border = (x + 1 < outWidth && labelAt(x + 1, y) !== label) ||
                       (y + 1 < outHeight && labelAt(x, y + 1) !== label);
        if (border) {
          for (let c = 0; c < 3; ++c) out[pixel + c] = Math.floor(out[pixel + c] * 3 / 10);
        }
      }
    }
  }

  // The heat ramp, t in [0, 1]: black - purple - red - orange - pale yellow.
  function heatColour(t) {
    const position = Math.min(1, Math.max(0, t)) * 4;
    const low = Math.min(Math.floor(position), 3);
    const f = position - low;
    return [0, 1, 2].map(
        (c) => Math.round(HEAT_STOPS[low][c] + f * (HEAT_STOPS[low + 1][c] - HEAT_STOPS[low][c])));
  }

  // A cross (outlined in black) inside a ring, centred on output pixel (cx, cy).
  function drawTargetMarker(out, outWidth, outHeight, cx, cy, armPx) {
    const ringPx = armPx + 3;
    const set = (x, y, colour) => {
      if (x < 0 || y < 0 || x >= outWidth || y >= outHeight) return;
      out.set(colour, (y * outWidth + x) * 3);
    };
    for (let dy = -ringPx - 1; dy <= ringPx + 1; ++dy) {
      for (let dx = -ringPx - 1; dx <= ringPx + 1; ++dx) {
        const ax = Math.abs(dx);
        const ay = Math.abs(dy);
        const arm = (dx === 0 && ay <= armPx) || (dy === 0 && ax <= armPx);
        const outline = (ax <= 1 && ay <= armPx + 1) || (ay <= 1 && ax <= armPx + 1);
        const d2Times4 = 4 * (dx * dx + dy * dy);
        const ring = d2Times4 >= (2 * ringPx - 1) * (2 * ringPx - 1) &&
                     d2Times4 <= (2 * ringPx + 1) * (2 * ringPx + 1);
        if (arm || ring) {
          set(cx + dx, cy + dy, MARKER_COLOUR);
        } else if (outline) {
          set(cx + dx, cy + dy, MARKER_OUTLINE);
        }
      }
    }
  }

  function drawHeatmap(out, view, data, scale) {
    const size = view.heatmap_size;
    const heatmap = data.heatmap;  // bytes scaled to the peak (255)
    if (!heatmap || size <= 0 || heatmap.length !== size * size) return;
    const outWidth = view.width * scale;
    const outHeight = view.height * scale;
    // Bilinear between heatmap cell centres.
    const taps = (outputPx) => Array.from({length: outputPx}, (_, i) => {
      const position = Math.min(size - 1, Math.max(0, (i + 0.5) * size / outputPx - 0.5));
      const low = Math.floor(position);
      return {low, high: Math.min(low + 1, size - 1), f: position - low};
    });
    const columns = taps(outWidth);
    const rows = taps(outHeight);
    for (let y = 0; y < outHeight; ++y) {
      const row = rows[y];
      const top = row.low * size;
      const bottom = row.high * size;
      for (let x = 0; x < outWidth; ++x) {
        const column = columns[x];
        const upper = heatmap[top + column.low] +
            column.f * (heatmap[top + column.high] - heatmap[top + column.low]);
        const lower = heatmap[bottom + column.low] +
            column.f * (heatmap[bottom + column.high] - heatmap[bottom + column.low]);
        const t = (upper + row.f * (lower - upper)) / 255;
        const heat = heatColour(t);
        const alpha = 0.15 + 0.65 * Math.min(1, Math.max(0, t));
        const pixel = (y * outWidth + x) * 3;
        for (let c = 0; c < 3; ++c) {
          out[pixel + c] = Math.round(heat[c] * alpha + out[pixel + c] * (1 - alpha));
        }
      }
    }
    const cx = Math.min(outWidth - 1, Math.max(0, Math.floor(view.argmax_px[0] * scale)));
    const cy = Math.min(outHeight - 1, Math.max(0, Math.floor(view.argmax_px[1] * scale)));
    drawTargetMarker(out, outWidth, outHeight, cx, cy, 2 + 2 * scale);
  }

  // FNV-1a over RGB bytes (the suite computes the same over DrawView's pixels).
  function fnv1a(bytes, stride) {
    let hash = 0x811c9dc5;
    for (let i = 0; i < bytes.length; i += stride) {
      for (let c = 0; c < 3; ++c) {
        hash ^= bytes[i + c];
        hash = Math.imul(hash, 0x01000193) >>> 0;
      }
    }
    return hash.toString(16).padStart(8, '0');
  }

  function drawView(panel, view, data, groups, overlay) {
    const scale = viewScale(view);
    const canvas = panel.canvas;
    const outWidth = view.width * scale;
    const outHeight = view.height * scale;
    if (canvas.width !== outWidth) canvas.width = outWidth;
    if (canvas.height !== outHeight) canvas.height = outHeight;
    const rgb = upscaledBase(view, data, scale);
    if (overlay === 'groups') drawGroups(rgb, view, data, groups, scale);
    if (overlay === 'heatmap') drawHeatmap(rgb, view, data, scale);
    const context = canvas.getContext('2d', {willReadFrequently: true});
    const image = context.createImageData(outWidth, outHeight);
    for (let p = 0, q = 0; p < rgb.length; p += 3, q += 4) {
      image.data[q] = rgb[p];
      image.data[q + 1] = rgb[p + 1];
      image.data[q + 2] = rgb[p + 2];
      image.data[q + 3] = 255;
    }
    context.putImageData(image, 0, 0);
  }

  // Per canvas, FNV-1a of what it shows (read back from the canvas, RGB).
  function canvasChecksums() {
    return panels.map((panel) => {
      const canvas = panel.canvas;
      return fnv1a(canvas.getContext('2d', {willReadFrequently: true}).getImageData(0, 0, canvas.width, canvas.height).data, 4);
    });
  }

  // ------------------------------------------------------------------------------------------
  // 5. Page

  const trace = JSON.parse(document.getElementById('trace').textContent);
  const steps = trace.steps;
  const state = {step: 0, block: 0, overlay: 'groups'};
  let decoded = [];  // [step][view]: {rgb, labels, heatmap}
  let panels = [];   // [view]: {figure, canvas, count, legend, groups}
  let actionElement = null;  // the summary's action line, per step

  function element(tag, className, text) {
    const node = document.createElement(tag);
    if (className) node.className = className;
    if (text !== undefined) node.textContent = text;
    return node;
  }

  function blockCount(step) {
    return Math.max(0, ...steps[step].views.map((view) => view.blocks.length));
  }

  function fillSummary() {
    const first = steps[0];
    const summary = document.getElementById('summary');
    const add = (term, value, className) => {
      summary.append(element('dt', '', term));
      const dd = element('dd', className || '', value);
      dd.title = value;  // the whole text where the line is cut
      summary.append(dd);
      return dd;
    };
    add('task', first.task + ' (' + first.variant + ', seed ' + first.seed + ')');
    add('language goal', first.language);
    add('model', first.config ? first.model + ' (' + first.config + ')' : first.model);
    add('schedule', first.schedule || 'none');
    add('segments', first.segment_source);
    const outcome = trace.outcome;
    if (outcome) {
      add('outcome', (outcome.success ? 'success' : 'failed') + ': ' + outcome.reason +
          ' (' + outcome.steps + ' steps)', outcome.success ? 'success' : 'failure');
    } else {
      add('outcome', 'none (a single forward pass, not an episode)');
    }
    add('steps', String(steps.length));
    actionElement = add('action', '');
  }

  function actionText(action) {
    const f = (values, digits) => values.map((value) => value.toFixed(digits)).join(', ');
    return 'target (' + f(action.target_W, 3) + ') m, euler (' + f(action.euler_xyz_deg, 1) +
        ') deg, gripper ' + (action.gripper_open ? 'open' : 'closed') +
        (action.ignore_collisions ? ', ignoring collisions' : '');
  }

  function buildPanels() {
    const container = document.getElementById('views');
    container.replaceChildren();
    panels = steps[state.step].views.map((view, index) => {
      const figure = element('figure', 'view');
      const caption = element('figcaption');
      caption.append(element('span', 'camera', view.camera));
      const count = element('span', 'count');
      caption.append(count);
      const canvas = element('canvas');
      canvas.dataset.view = String(index);
      canvas.setAttribute('aria-label', view.camera + ' view');
      const legend = element('ul', 'legend');
      figure.append(caption, canvas, legend);
      container.append(figure);
      canvas.addEventListener('mousemove', (event) => showTooltip(index, canvas, event));
      canvas.addEventListener('mouseleave', hideTooltip);
      return {figure, canvas, count, legend};
    });
  }

  function fillLegend(panel, view, groups) {
    const items = [];
    const maxAttention = Math.max(1e-12, ...groups.tokenAttention);
    groups.tokenMembers.forEach((members, token) => {
      const item = element('li');
      const swatch = element('span', 'swatch');
      swatch.style.background = cssColour(tokenColour(token));
      const names = members.map((segment) => segmentName(view, segment)).join(', ');
      const label = element('span', 'names', 'token ' + token + ': ' + names);
      label.title = names;
      const bar = element('span', 'bar');
      const fill = element('span');
      fill.style.width = (100 * groups.tokenAttention[token] / maxAttention).toFixed(1) + '%';
      bar.title = 'goal attention ' + groups.tokenAttention[token].toFixed(4);
      bar.append(fill);
      const value = element('span', 'value', groups.tokenAttention[token].toFixed(3));
      item.append(swatch, label, bar, value);
      items.push(item);
    });
    const pruned = [];
    groups.prunedInBlock.forEach((block, segment) => {
      if (block > 0) pruned.push(segmentName(view, segment) + ' (block ' + block + ')');
    });
    if (pruned.length > 0) {
      const item = element('li', 'pruned');
      const names = element('span', 'names', 'pruned: ' + pruned.join(', '));
      names.title = names.textContent;
      item.append(element('span', 'swatch'), names);
      items.push(item);
    }
    panel.legend.replaceChildren(...items);
  }

  function render() {
    const step = steps[state.step];
    const blocks = blockCount(state.step);
    const stepSlider = document.getElementById('step-slider');
    const blockSlider = document.getElementById('block-slider');
    stepSlider.max = String(steps.length - 1);
    stepSlider.value = String(state.step);
    blockSlider.max = String(blocks);
    blockSlider.value = String(state.block);
    document.getElementById('step-label').textContent =
        (state.step + 1) + '/' + steps.length + ' (episode step ' + step.step + ')';
    document.getElementById('block-label').textContent = state.block + '/' + blocks;
    for (const input of document.querySelectorAll('input[name=overlay]')) {
      input.checked = input.value === state.overlay;
    }
    const schedule = step.schedule ? step.schedule.split(',') : [];
    let info;
    if (blocks === 0) {
      info = 'No blocks in this trace (model ' + step.model + '): the segments as they are.';
    } else if (state.block === 0) {
      info = 'Before the first block: every segment is its own token.';
    } else {
      const kind = step.views.find((view) => view.blocks.length >= state.block)
                       .blocks[state.block - 1].kind;
      info = 'After block ' + state.block + ' of ' + blocks + ': ' + kind +
          (schedule[state.block - 1] ? ' (' + schedule[state.block - 1] + ')' : '') + '.';
    }
    document.getElementById('block-info').textContent = info;
    actionElement.textContent = actionText(step.action);
    actionElement.title = actionElement.textContent;
    step.views.forEach((view, index) => {
      const block = Math.min(state.block, view.blocks.length);
      const groups = groupsAfterBlock(view, block);
      const panel = panels[index];
      panel.groups = groups;
      drawView(panel, view, decoded[state.step][index], groups, state.overlay);
      const pruned = groups.prunedInBlock.filter((b) => b > 0).length;
      panel.count.textContent = groups.tokenMembers.length + ' tokens, ' +
          view.segments.length + ' segments' + (pruned ? ', ' + pruned + ' pruned' : '');
      fillLegend(panel, view, groups);
    });
  }

  function setState(changes) {
    const previousStep = state.step;
    Object.assign(state, changes);
    state.step = Math.max(0, Math.min(steps.length - 1, Math.trunc(state.step) || 0));
    if (state.step !== previousStep && steps[state.step].views.length !== panels.length) {
      buildPanels();
    }
    state.block = Math.max(0, Math.min(blockCount(state.step), Math.trunc(state.block) || 0));
    if (!['groups', 'heatmap', 'rgb'].includes(state.overlay)) state.overlay = 'groups';
    hideTooltip();
    render();
  }

  // ---- Tooltip: the segment under the pointer, its token and goal attention.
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
      lines.push(groups.block === 0 ? 'goal attention: not yet (before block 1)'
                                    : 'goal attention ' + groups.tokenAttention[token].toFixed(4));
    } else {
      lines.push('pruned in block ' + groups.prunedInBlock[segment] + ' (score ' +
                 groups.prunedScore[segment].toFixed(4) + ')');
    }
    return lines.join('\n');
  }

  function showTooltip(viewIndex, canvas, event) {
    const view = steps[state.step].views[viewIndex];
    const data = decoded[state.step][viewIndex];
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
    tooltip.textContent = tooltipText(view, panels[viewIndex].groups, segment);
    tooltip.hidden = false;
    tooltip.style.left = (event.clientX + 14) + 'px';
    tooltip.style.top = (event.clientY + 14) + 'px';
  }

  function hideTooltip() {
    tooltip.hidden = true;
  }

  // ---- Controls, keys and the URL fragment (#step=S&block=K|last&overlay=groups|heatmap|rgb).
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
    document.addEventListener('keydown', (event) => {
      if (event.altKey || event.ctrlKey || event.metaKey) return;
      const moves = {
        ArrowLeft: {block: state.block - 1},
        ArrowRight: {block: state.block + 1},
        ArrowUp: {step: state.step - 1},
        ArrowDown: {step: state.step + 1},
        h: {overlay: state.overlay === 'heatmap' ? 'groups' : 'heatmap'},
        H: {overlay: state.overlay === 'heatmap' ? 'groups' : 'heatmap'},
      };
      const change = moves[event.key];
      if (!change) return;
      event.preventDefault();
      setState(change);
    });
    window.addEventListener('hashchange', () => setState(parseFragment()));
  }

  function parseFragment() {
    const parameters = new URLSearchParams(location.hash.slice(1));
    const changes = {};
    if (parameters.has('step')) changes.step = Number(parameters.get('step')) || 0;
    if (parameters.has('overlay')) changes.overlay = parameters.get('overlay');
    if (parameters.has('block')) {
      const block = parameters.get('block');
      changes.block = block === 'last' ? Number.MAX_SAFE_INTEGER : Number(block) || 0;
    }
    return changes;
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

  // #selftest: after the first draw, press Right once and hover the first labelled pixel of
  // the first view; the results go into #gos-status for the suite to read from the DOM.
  function selfTest() {
    const before = {block: state.block, checksum: canvasChecksums().join(',')};
    document.dispatchEvent(new KeyboardEvent('keydown', {key: 'ArrowRight', bubbles: true}));
    statusElement.dataset.blockBefore = String(before.block);
    statusElement.dataset.checksumBefore = before.checksum;
    statusElement.dataset.blockAfter = String(state.block);
    statusElement.dataset.checksumAfter = canvasChecksums().join(',');
    // What the suite compares with GroupsAfterBlock and TokenColour (studio/overlay.h).
    statusElement.dataset.groups =
        panels.map((panel) => Array.from(panel.groups.tokenOfSegment).join(',')).join(';');
    statusElement.dataset.palette =
        Array.from({length: 40}, (_, token) => tokenColour(token).join(',')).join(';');
    const view = steps[state.step].views[0];
    const labels = decoded[state.step][0].labels;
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
    buildPanels();
    connectControls();
    return Promise.all(steps.map((step) => Promise.all(step.views.map(decodeView))))
        .then((views) => {
          decoded = views;
          setState(parseFragment());
          if (statusElement.dataset.state === 'error') return;
          statusElement.dataset.checksum = canvasChecksums().join(',');
          if (new URLSearchParams(location.hash.slice(1)).has('selftest')) selfTest();
          if (statusElement.dataset.state !== 'error') statusElement.dataset.state = 'ready';
        });
  }

  try {
    start().catch((error) => reportError(String(error && error.stack || error)));
  } catch (error) {
    reportError(String(error && error.stack || error));
  }
})();
