// The GoS Studio HTML snapshot viewer, part 2 of 3: draws a trace's views block by block in the
// browser. Reads only the JSON in <script id="trace"> (studio/snapshot.cc, SnapshotTraceJson).
// Every text from the trace reaches the page through textContent or an attribute, never as
// markup.
//
// Section 5, the page: the trace's data, the summary, the step review, the panes (one per
// trace) and the time cursor. The other panels, the controls and the start:
// snapshot_viewer_panels.js; errors, palette, trace data and drawing: snapshot_viewer_data.js.
// (snapshot_embed.cmake puts the visual style, snapshot_viewer_data.js, snapshot_viewer.js and
// snapshot_viewer_panels.js, in that order, into one strict-mode closure: each file holds
// declarations that the others use, and nothing reaches the page's globals.)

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
      if (step.anchor_line) line('', prefix + step.anchor_line);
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
