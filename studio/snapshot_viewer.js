// The GoS Studio HTML snapshot viewer: draws a trace's views block by block in the browser.
// Reads only the JSON in <script id="trace"> (studio/snapshot.cc, SnapshotTraceJson). Every
// text from the trace reaches the page through textContent or an attribute, never as markup.
//
// Sections:
//   1. Errors        - any error is written into #gos-errors and #gos-status (the suite's check)
//   2. Palette       - the token colours: GOS_STYLE, generated from studio/visual_style.{h,cc}
//                      and placed before this script at build time (studio/snapshot.cmake)
//   3. Trace data    - run-length labels, base64, groups and lineage after block k
//                      (GroupsAfterBlock, TokenLineage in studio/overlay.h)
//   4. Drawing       - groups, heatmap and image overlays into each view's canvas; the
//                      targets as an SVG layer over it
//   5. Page          - summary, step review, panes (one per trace), legends, tooltip, goal
//                      parts, plots, influence, controls, the time cursor, keys, URL fragment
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

  // TokenColour / PaletteColour in studio/visual_style.h: colour n of the generated palette.
  function tokenColour(index) {
    if (index < 0) return GOS_STYLE.prunedColour;
    return GOS_STYLE.palette[index % GOS_STYLE.palette.length];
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
    const tokenLineage = lineageAfterBlock(view, block);
    return {block, tokenOfSegment, prunedInBlock, prunedScore, tokenMembers, tokenAttention,
            tokenLineage};
  }

  // TokenLineage (studio/overlay.h): per alive token after block k, the segment whose colour it
  // carries; a merge group's token takes its heaviest input's (the first on a tie), a token
  // passed on untouched keeps its own.
  function lineageAfterBlock(view, block) {
    let lineage = view.segments.map((segment, index) => index);
    let members = view.segments.map((segment, index) => [index]);
    for (let b = 0; b < block; ++b) {
      const next = view.blocks[b];
      const previousOf = new Map(members.map((m, t) => [m.join(','), t]));
      const nextLineage = next.tokens.map(() => -1);
      for (const group of next.groups) {
        if (group.token < 0 || group.token >= nextLineage.length) continue;
        let best = -1;
        group.inputs.forEach((input, i) => {
          if (input < 0 || input >= lineage.length) return;
          if (best < 0 || (group.weights[i] || 0) > group.weights[best]) best = i;
        });
        if (best >= 0) nextLineage[group.token] = lineage[group.inputs[best]];
      }
      next.tokens.forEach((token, t) => {
        if (nextLineage[t] >= 0) return;
        const previous = previousOf.get(token.members.join(','));
        if (previous !== undefined) {
          nextLineage[t] = lineage[previous];
        } else {
          nextLineage[t] = token.members.length > 0 ? token.members[0] : 0;
        }
      });
      lineage = nextLineage;
      members = next.tokens.map((token) => token.members);
    }
    return lineage;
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
  const BLEND_TOKEN_PERCENT = GOS_STYLE.blendTokenPercent;
  const HATCH_PERIOD_PX = GOS_STYLE.hatchPeriodPx;
  const MARKER_COLOUR = GOS_STYLE.predictedColour;
  const MARKER_OUTLINE = GOS_STYLE.markerOutline;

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
          const colour = tokenColour(groups.tokenLineage[groups.tokenOfSegment[label]]);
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
    const heatmap = data.heatmap;  // heat levels x 255 (studio/visual_style.h's normalisation)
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
        const heat = GOS_STYLE.heatLevels[Math.min(255, Math.max(0, Math.floor(t * 255 + 0.5)))];
        const alpha = heat[3];
        const pixel = (y * outWidth + x) * 3;
        for (let c = 0; c < 3; ++c) {
          out[pixel + c] = (heat[c] * alpha + out[pixel + c] * (256 - alpha) + 128) >> 8;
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

  // The targets over a view's canvas, as an SVG layer (so the canvas stays DrawView's pixels):
  // the policy's 3D target (cyan cross in a ring) and the expert's reference (green X in a
  // square), each where the view's rig camera sees it (null: the wrist, or not traced).
  const SVG = 'http://www.w3.org/2000/svg';
  function svgElement(tag, attributes) {
    const node = document.createElementNS(SVG, tag);
    for (const [key, value] of Object.entries(attributes)) node.setAttribute(key, String(value));
    return node;
  }
  function drawTargets(panel, view) {
    const svg = panel.svg;
    const scale = viewScale(view);
    const width = view.width * scale;
    const height = view.height * scale;
    svg.setAttribute('width', String(width));
    svg.setAttribute('height', String(height));
    svg.replaceChildren();
    const arm = 2 + 2 * scale;
    const inside = (p) => p && p[0] >= 0 && p[1] >= 0 && p[0] <= view.width && p[1] <= view.height;
    const colour = (rgb) => cssColour(rgb);
    if (inside(view.predicted_px)) {
      const x = view.predicted_px[0] * scale;
      const y = view.predicted_px[1] * scale;
      const stroke = colour(GOS_STYLE.predictedColour);
      const group = svgElement('g', {class: 'predicted', stroke, 'stroke-width': 2, fill: 'none'});
      group.append(svgElement('line', {x1: x - arm, y1: y, x2: x + arm, y2: y}),
                   svgElement('line', {x1: x, y1: y - arm, x2: x, y2: y + arm}),
                   svgElement('circle', {cx: x, cy: y, r: arm + 3}));
      svg.append(group);
    }
    if (inside(view.reference_px)) {
      const x = view.reference_px[0] * scale;
      const y = view.reference_px[1] * scale;
      const stroke = colour(GOS_STYLE.referenceColour);
      const group = svgElement('g', {class: 'reference', stroke, 'stroke-width': 2, fill: 'none'});
      group.append(svgElement('line', {x1: x - arm, y1: y - arm, x2: x + arm, y2: y + arm}),
                   svgElement('line', {x1: x - arm, y1: y + arm, x2: x + arm, y2: y - arm}),
                   svgElement('rect', {x: x - arm - 2, y: y - arm - 2, width: 2 * arm + 4,
                                       height: 2 * arm + 4}));
      svg.append(group);
    }
  }

  // ------------------------------------------------------------------------------------------
  // 5. Page

  const trace = JSON.parse(document.getElementById('trace').textContent);
  const steps = trace.steps;
  const state = {step: 0, block: 0, overlay: 'groups'};
  // One pane per trace (the second: gos snapshot --trace A --trace B), sharing the cursor.
  let panes = [];  // {episode, label, container, panels: [{figure, canvas, svg, count, legend, groups}], decoded}

  function element(tag, className, text) {
    const node = document.createElement(tag);
    if (className) node.className = className;
    if (text !== undefined) node.textContent = text;
    return node;
  }

  function stepOf(episode) {
    return episode.steps[Math.min(state.step, episode.steps.length - 1)];
  }

  function blockCount(step) {
    return Math.max(0, ...step.views.map((view) => view.blocks.length));
  }

  function fixed(values, digits) {
    return values.map((value) => value.toFixed(digits)).join(', ');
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
    const failing = trace.first_failing_step;
    const failingText = failing >= 0
        ? 'step ' + steps[failing].step + ': ' + (steps[failing].result ? steps[failing].result.line : '')
        : (steps.some((step) => step.result) ? 'none: every step within the reference' : 'no step results');
    add('first failing step', failingText, failing >= 0 ? 'failure' : '').id = 'first-failing';
    add('goal parts', trace.goal_parts.length ? trace.goal_parts.join(', ') : 'unknown task');
    if (trace.compare) {
      add('compared with', (trace.compare.name || 'trace B') + ' (' + trace.compare.steps[0].model + ')');
    }
  }

  function actionText(action) {
    return '(' + fixed(action.target_W, 3) + ') m, euler (' + fixed(action.euler_xyz_deg, 1) +
        ') deg, gripper ' + (action.gripper_open ? 'open' : 'closed') +
        (action.ignore_collisions ? ', ignoring collisions' : '');
  }

  // ---- The step review: where the policy aimed and where the expert would have, the errors
  // and what the executor did; and a table of every step.
  function fillStepDetail() {
    const box = document.getElementById('step-detail');
    box.replaceChildren();
    for (const pane of panes) {
      const step = stepOf(pane.episode);
      const prefix = panes.length > 1 ? pane.label + ': ' : '';
      const expert = step.model === 'expert';
      const line = (className, text) => {
        const p = element('p', 'line ' + className, text);
        p.title = text;
        box.append(p);
        return p;
      };
      line('predicted', prefix + 'step ' + step.step + (expert ? ', the expert\'s own action ' : ', predicted target ') +
           actionText(step.action)).id = pane.label === 'A' ? 'predicted-line' : '';
      const result = step.result;
      if (!result) {
        line('', prefix + 'no step result (one forward pass, not a closed-loop step)');
        continue;
      }
      if (result.reference && !expert) {
        line('reference', prefix + 'reference target (the expert, ' + result.reference_phase + ') ' +
             actionText(result.reference)).id = pane.label === 'A' ? 'reference-line' : '';
      }
      line(result.fails || result.stuck ? 'bad' : '', prefix + result.line);
      line('', prefix + 'check after the step: ' + result.check);
    }
  }

  function fillStepsTable() {
    const table = document.getElementById('steps-table');
    const header = element('tr');
    for (const name of ['step', 'target error', 'rotation error', 'gripper', 'executor', 'stuck', 'check']) {
      header.append(element('th', '', name));
    }
    table.replaceChildren(header);
    steps.forEach((step, index) => {
      const r = step.result;
      const row = element('tr', r && r.fails ? 'fails' : '');
      if (r && r.stuck) row.classList.add('stuck');
      if (index === trace.first_failing_step) row.classList.add('first-failing');
      row.dataset.index = String(index);
      const cells = r ? [
        String(step.step) + (index === trace.first_failing_step ? ' (first failing)' : ''),
        r.reference && step.model !== 'expert' ? r.translation_error_mm.toFixed(0) + ' mm' : '-',
        r.reference && step.model !== 'expert' ? r.rotation_error_deg.toFixed(1) + ' deg' : '-',
        r.gripper_agrees ? 'agrees' : 'disagrees', r.executor, r.stuck ? 'STUCK' : '', r.check,
      ] : [String(step.step), '-', '-', '-', '-', '', 'no result'];
      for (const text of cells) row.append(element('td', '', text));
      row.addEventListener('click', () => setState({step: index}));
      table.append(row);
    });
  }

  // ---- Panes: one per trace, each with a grid of views.
  function buildPanes() {
    const container = document.getElementById('panes');
    container.replaceChildren();
    const episodes = [{episode: trace, label: 'A'}];
    if (trace.compare) episodes.push({episode: trace.compare, label: 'B'});
    panes = episodes.map(({episode, label}) => {
      const box = element('section', 'pane');
      box.dataset.pane = label;
      if (episodes.length > 1) {
        box.append(element('h2', '', label + ': ' + (episode.name || 'trace ' + label) + ' (' +
                                      episode.steps[0].model + ')'));
      }
      const views = element('main', 'views');
      if (label === 'A') views.id = 'views';
      box.append(views);
      container.append(box);
      return {episode, label, container: views, panels: [], decoded: []};
    });
    for (const pane of panes) buildPanels(pane);
  }

  function buildPanels(pane) {
    pane.container.replaceChildren();
    pane.panels = stepOf(pane.episode).views.map((view, index) => {
      const figure = element('figure', 'view');
      const caption = element('figcaption');
      caption.append(element('span', 'camera', view.camera));
      const count = element('span', 'count');
      caption.append(count);
      const stage = element('div', 'stage');
      const canvas = element('canvas');
      canvas.dataset.view = String(index);
      canvas.setAttribute('aria-label', view.camera + ' view');
      const svg = svgElement('svg', {'aria-hidden': 'true'});
      stage.append(canvas, svg);
      const legend = element('ul', 'legend');
      figure.append(caption, stage, legend);
      pane.container.append(figure);
      canvas.addEventListener('mousemove', (event) => showTooltip(pane, index, canvas, event));
      canvas.addEventListener('mouseleave', hideTooltip);
      return {figure, canvas, svg, count, legend};
    });
  }

  function legendItem(colour, text, value, maxValue, className) {
    const item = element('li', className || '');
    const swatch = element('span', 'swatch');
    if (colour) swatch.style.background = cssColour(colour);
    const label = element('span', 'names', text);
    label.title = text;
    const bar = element('span', 'bar');
    const fill = element('span');
    fill.style.width = (100 * value / Math.max(1e-12, maxValue)).toFixed(1) + '%';
    bar.title = value.toFixed(4);
    bar.append(fill);
    item.append(swatch, label, bar, element('span', 'value', value.toFixed(3)));
    return item;
  }

  function fillLegend(panel, view, groups) {
    const items = [];
    const block = groups.block > 0 ? view.blocks[groups.block - 1] : null;
    const maxAttention = Math.max(1e-12, ...groups.tokenAttention,
                                  ...(block ? block.pruned.map((p) => p.score) : []));
    const rows = groups.tokenMembers.map((members, token) => ({
      value: groups.tokenAttention[token],
      item: legendItem(tokenColour(groups.tokenLineage[token]),
                       'token ' + token + ': ' + members.map((s) => segmentName(view, s)).join(', '),
                       groups.tokenAttention[token], maxAttention),
    }));
    // At a prune block, the tokens it dropped sorted in with the kept ones by score, so the
    // cut shows where it fell.
    if (block && block.kind === 'prune') {
      for (const pruned of block.pruned) {
        rows.push({value: pruned.score,
                   item: legendItem(null, 'pruned here: ' + pruned.members.map((s) => segmentName(view, s)).join(', '),
                                    pruned.score, maxAttention, 'pruned-here')});
      }
      rows.sort((a, b) => b.value - a.value);
    }
    for (const row of rows) items.push(row.item);
    const pruned = [];
    groups.prunedInBlock.forEach((b, segment) => {
      if (b > 0 && b < groups.block) pruned.push(segmentName(view, segment) + ' (block ' + b + ')');
    });
    if (pruned.length > 0) {
      const item = element('li', 'pruned');
      const names = element('span', 'names', 'pruned earlier: ' + pruned.join(', '));
      names.title = names.textContent;
      item.append(element('span', 'swatch'), names);
      items.push(item);
    }
    panel.legend.replaceChildren(...items);
  }

  function renderPane(pane) {
    const step = stepOf(pane.episode);
    const paneIndex = Math.min(state.step, pane.episode.steps.length - 1);
    if (pane.panels.length !== step.views.length) buildPanels(pane);
    step.views.forEach((view, index) => {
      const block = Math.min(state.block, view.blocks.length);
      const groups = groupsAfterBlock(view, block);
      const panel = pane.panels[index];
      panel.groups = groups;
      drawView(panel, view, pane.decoded[paneIndex][index], groups, state.overlay);
      drawTargets(panel, view);
      const pruned = groups.prunedInBlock.filter((b) => b > 0).length;
      panel.count.textContent = groups.tokenMembers.length + ' tokens of ' +
          view.segments.length + ' segments' + (pruned ? ', ' + pruned + ' segments pruned' : '') +
          (block > 0 ? ', after ' + GOS_STYLE.blockLetters[view.blocks[block - 1].kind] + block : '');
      fillLegend(panel, view, groups);
    });
  }

  function render() {
    const step = steps[state.step];
    const blocks = blockCount(step);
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
      info = 'After block ' + state.block + ' of ' + blocks + ': ' + GOS_STYLE.blockLetters[kind] +
          ' ' + kind + (schedule[state.block - 1] ? ' (' + schedule[state.block - 1] + ')' : '') + '.';
    }
    document.getElementById('block-info').textContent = info;
    fillStepDetail();
    for (const row of document.querySelectorAll('#steps-table tr[data-index]')) {
      row.classList.toggle('current', Number(row.dataset.index) === state.step);
    }
    for (const pane of panes) renderPane(pane);
    fillTimeCursor();
    fillGoalParts();
    fillInfluence();
    fillPlots();
  }

  // The address follows the state (replaceState: no history entry per key, no hashchange);
  // the suite's flags (selftest, dumpcanvas) stay.
  function writeFragment() {
    const blocks = blockCount(steps[state.step]);
    const parameters = new URLSearchParams(location.hash.slice(1));
    const parts = ['step=' + state.step, 'block=' + (state.block === blocks ? 'last' : state.block),
                   'overlay=' + state.overlay];
    for (const flag of ['selftest', 'dumpcanvas']) {
      if (parameters.has(flag)) parts.push(parameters.get(flag) ? flag + '=' + parameters.get(flag) : flag);
    }
    const fragment = '#' + parts.join('&');
    if (location.hash !== fragment) history.replaceState(null, '', fragment);
  }

  function setState(changes) {
    Object.assign(state, changes);
    state.step = Math.max(0, Math.min(steps.length - 1, Math.trunc(state.step) || 0));
    state.block = Math.max(0, Math.min(blockCount(steps[state.step]), Math.trunc(state.block) || 0));
    if (!['groups', 'heatmap', 'rgb'].includes(state.overlay)) state.overlay = 'groups';
    hideTooltip();
    render();
    writeFragment();
  }

  // ---- The time cursor: every step's blocks in one strip; a click sets both.
  function fillTimeCursor() {
    const strip = document.getElementById('time-cursor');
    if (strip.childElementCount !== steps.length) {
      strip.replaceChildren();
      steps.forEach((step, index) => {
        const box = element('span', 'step');
        if (step.result && step.result.fails) box.classList.add('fails');
        if (step.result && step.result.stuck) box.classList.add('stuck');
        if (index === trace.first_failing_step) box.classList.add('first-failing');
        box.title = 'step ' + step.step + (step.result ? ': ' + step.result.line : '');
        for (let k = 0; k <= blockCount(step); ++k) {
          const button = element('button');
          button.type = 'button';
          button.tabIndex = -1;
          button.title = 'step ' + step.step + ', block ' + k;
          button.addEventListener('click', () => setState({step: index, block: k}));
          box.append(button);
        }
        strip.append(box);
      });
    }
    Array.from(strip.children).forEach((box, index) => {
      Array.from(box.children).forEach((button, k) => {
        button.classList.toggle('current', index === state.step && k === state.block);
      });
    });
  }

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
})();
