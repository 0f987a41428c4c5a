// The GoS Studio HTML snapshot viewer, part 1 of 3: what does not depend on the page.
// Sections:
//   1. Errors        - any error is written into #gos-errors and #gos-status (the suite's check)
//   2. Palette       - the token colours: GOS_STYLE, generated from studio/visual_style.{h,cc}
//                      and placed before this script at build time (studio/snapshot.cmake)
//   3. Trace data    - run-length labels, base64, groups and lineage after block k
//                      (GroupsAfterBlock, TokenLineage in studio/overlay.h)
//   4. Drawing       - groups, heatmap and image overlays into each view's canvas; the
//                      targets as an SVG layer over it
// (snapshot_embed.cmake puts the visual style, snapshot_viewer_data.js, snapshot_viewer.js and
// snapshot_viewer_panels.js, in that order, into one strict-mode closure: each file holds
// declarations that the others use, and nothing reaches the page's globals.)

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
