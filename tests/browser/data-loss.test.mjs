// The user's work is never lost silently: refused session files change nothing, a full storage
// and a stale copy are reported, two tabs keep both their works, a share link leaves the stored
// work untouched, and a sandboxed frame without storage still calculates and says so, with its
// engine in a worker.
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { createServer } from 'node:http';
import { join } from 'node:path';
import { after, before, test } from 'node:test';
import { ROOT, SINGLE_URL, eventually, launch, newContext, openApp, paper, pointList, stored } from './helpers.mjs';

let browser;
before(async () => { browser = await launch(); });
after(() => browser?.close());

const MAIN = 'procrustes-calculator/session';
const storedMain = (page) => page.evaluate((k) => localStorage.getItem(k), MAIN);
const panes = async (page) => [await page.getByTestId('points-a').inputValue(), await page.getByTestId('points-b').inputValue()];
/** Every stored session (main copy and tabs' own copies), as text. */
const allSessions = (page) => page.evaluate(() => Object.keys(localStorage).filter((k) => k.startsWith('procrustes-calculator/')).map((k) => localStorage.getItem(k)).join('\n'));

/** A distinctive point list: the paper's A with point 1 renamed. */
const listWith = (id) => pointList([id, ...paper.ids.slice(1)], paper.a);

/** The first bytes of a PNG image. */
const PNG = Buffer.from('89504e470d0a1a0a0000000d4948445200000001000000010806000000' + '1f15c4890000000d49444154789c626001000000ffff03000006000557bfabd40000000049454e44ae426082', 'hex');

const SESSIONS = [
  ['state missing', JSON.stringify({ format: 'procrustes-calculator-session', version: 2, savedAt: '2026-01-01T00:00:00Z' }), /has no saved state/],
  ['state a string', JSON.stringify({ format: 'procrustes-calculator-session', version: 2, savedAt: '2026-01-01T00:00:00Z', state: 'frames' }), /the field "state" must be an object/],
  ['not JSON', 'frames: A, B\n1, 2, 3\n', /is not JSON/],
  ['a PNG', PNG, /is not JSON|not a session/],
];

test('a bad session file changes nothing and says what is wrong with it', async (t) => {
  const { page } = await openApp(t, browser);
  await page.getByTestId('points-a').fill(listWith('mine'));
  await stored(page, 'mine');
  const before = await panes(page);
  const storedBefore = await storedMain(page);
  for (const [what, body, message] of SESSIONS) {
    const name = `bad-${what.replace(/\W+/g, '-')}.json`;
    await page.getByTestId('session-file').setInputFiles({ name, mimeType: 'application/json', buffer: Buffer.from(body) });
    const notice = page.getByTestId('notice-session-error');
    await eventually(async () => {
      const text = await notice.innerText();
      assert.ok(text.includes(name), `${what}: notice names ${name}: ${text}`);
      assert.match(text, message, what);
      assert.match(text, /Nothing was changed/, what);
    });
    assert.deepEqual(await panes(page), before, `${what}: the panes changed`);
    assert.equal(await storedMain(page), storedBefore, `${what}: the stored work changed`);
    await notice.getByTestId('notice-dismiss').click();
    await notice.waitFor({ state: 'detached' });
  }
});

/** Fills localStorage with junk under a key of its own until nothing more of `floor` chars fits. */
function fillStorage(page, floor) {
  return page.evaluate((min) => {
    let size = 1 << 20;
    let n = 0;
    while (size >= min) {
      try {
        localStorage.setItem(`junk/${n++}`, 'x'.repeat(size));
      } catch {
        size >>= 1;
      }
    }
    return n;
  }, floor);
}

for (const [room, floor] of [['room for a small mark', 256], ['not a byte left', 1]]) {
  test(`a full storage (${room}): the failed save is reported, and after a reload the stale copy is named as such`, async (t) => {
    const { page } = await openApp(t, browser);
    await page.getByTestId('points-a').fill(listWith('kept'));
    await stored(page, 'kept');
    await fillStorage(page, floor);
    const typed = listWith('lost') + pointList(['extra'], [[1, 2, 3]]).repeat(40);
    await page.getByTestId('points-a').fill(typed);
    const failed = page.getByTestId('notice-save-failed');
    await eventually(async () => assert.match(await failed.innerText(), /could not be stored.*storage is full/s));
    assert.equal(await page.getByTestId('points-a').inputValue(), typed, 'the typed text stays in the pane');
    assert.match(await storedMain(page), /kept/);

    await page.reload();
    await page.getByTestId('points-a').waitFor();
    const stale = page.getByTestId('notice-stale');
    await eventually(async () => assert.match(await stale.innerText(), /This is the copy stored at .* could not be stored/s));
    assert.match(await page.getByTestId('points-a').inputValue(), /^point, x, y, z\nkept,/);
  });
}

test('two tabs editing at once: neither tab\'s text is lost; the tab that was behind says so', async (t) => {
  const context = await newContext(browser);
  const { page: one } = await openApp(t, browser, { context });
  const { page: two } = await openApp(t, browser, { context });
  // Both edit before either save is written (saves are debounced by 200 ms): at once, so that a
  // loaded machine does not turn this into one tab after the other (the next test's case).
  await Promise.all([one.getByTestId('points-a').fill(listWith('from-one')), two.getByTestId('points-a').fill(listWith('from-two'))]);
  await eventually(async () => {
    const all = await allSessions(one);
    assert.match(all, /from-one/, 'tab one\'s work is stored');
    assert.match(all, /from-two/, 'tab two\'s work is stored');
  });
  assert.match(await one.getByTestId('points-a').inputValue(), /from-one/);
  assert.match(await two.getByTestId('points-a').inputValue(), /from-two/);
  // Whichever saved second found the stored copy changed under it, and kept its work apart.
  await eventually(async () => {
    const behind = (await one.getByTestId('notice-other-tab').count()) + (await two.getByTestId('notice-other-tab').count());
    assert.equal(behind, 1, 'exactly one tab reports the other tab');
  });
});

test('two tabs, one after the other: the tab that was behind keeps its work and offers both copies', async (t) => {
  const context = await newContext(browser);
  const { page: one } = await openApp(t, browser, { context });
  const { page: two } = await openApp(t, browser, { context });
  await one.getByTestId('points-a').fill(listWith('first-one'));
  await stored(one, 'first-one');
  // Tab two had no edits of its own: it follows.
  await eventually(async () => assert.match(await two.getByTestId('points-a').inputValue(), /first-one/));
  await two.getByTestId('notice-adopted').waitFor();
  // Now both edit; tab one was last to follow nothing, so whichever saves later detaches.
  await two.getByTestId('points-b').fill(listWith('then-two'));
  await stored(two, 'then-two');
  await eventually(async () => assert.match(await one.getByTestId('points-b').inputValue(), /then-two/), 3000);
  await one.getByTestId('name-a').fill('edited in one');
  await two.getByTestId('name-a').fill('edited in two');
  await eventually(async () => {
    const all = await allSessions(one);
    assert.match(all, /edited in one/);
    assert.match(all, /edited in two/);
  });
  assert.equal(await one.getByTestId('name-a').inputValue(), 'edited in one');
  assert.equal(await two.getByTestId('name-a').inputValue(), 'edited in two');
});

test('a tab with no edits follows the other tab and says so', async (t) => {
  const context = await newContext(browser);
  const { page: editor } = await openApp(t, browser, { context });
  const { page: reader } = await openApp(t, browser, { context });
  await editor.getByTestId('points-b').fill(listWith('followed'));
  await eventually(async () => assert.match(await reader.getByTestId('points-b').inputValue(), /followed/));
  assert.match(await reader.getByTestId('notice-adopted').innerText(), /changes made in another tab/);
  assert.equal(await reader.getByTestId('notice-other-tab').count(), 0);
});

const fragment = (state) => `s2.${Buffer.from(JSON.stringify(state), 'utf8').toString('base64url')}`;

test('a share link over stored work: the stored work is untouched, and Back to my stored work restores it', async (t) => {
  const context = await newContext(browser);
  const { page } = await openApp(t, browser, { context });
  await page.getByTestId('points-a').fill(listWith('stored-work'));
  await page.getByTestId('name-a').fill('My station');
  await stored(page, 'My station');
  const before = await storedMain(page);
  await page.close();

  const link = fragment({ frames: [{ name: 'Linked A', text: listWith('linked') }, { name: 'Linked B', text: pointList(paper.ids, paper.b) }] });
  const { page: linked } = await openApp(t, browser, { context, query: `#${link}` });
  await linked.getByTestId('notice-link').waitFor();
  assert.match(await linked.getByTestId('notice-link').innerText(), /Your stored work is unchanged/);
  assert.equal(await linked.getByTestId('name-a').inputValue(), 'Linked A');
  // Edits to the link's points are kept apart too.
  await linked.getByTestId('name-b').fill('Linked B, edited');
  await eventually(async () => assert.match(await allSessions(linked), /Linked B, edited/));
  assert.equal(await storedMain(linked), before, 'the stored work changed byte for byte');

  await linked.getByTestId('back-to-stored').click();
  await eventually(async () => assert.equal(await linked.getByTestId('name-a').inputValue(), 'My station'));
  assert.match(await linked.getByTestId('points-a').inputValue(), /stored-work/);
  assert.equal(await linked.getByTestId('notice-link').count(), 0);
  assert.equal(await storedMain(linked), before);
});

/** Serves web/dist/single/ and a parent page that frames it with `sandbox`, on 127.0.0.1. */
async function serveSandboxed(t, sandbox) {
  const single = readFileSync(join(ROOT, 'web', 'dist', 'single', 'index.html'));
  const server = createServer((req, res) => {
    if (req.url === '/') {
      res.writeHead(200, { 'content-type': 'text/html; charset=utf-8' });
      res.end(`<!doctype html><title>wiki</title><iframe id="calc" src="/index.html" sandbox="${sandbox}" style="width:1200px;height:900px"></iframe>`);
    } else if (req.url === '/index.html') {
      res.writeHead(200, { 'content-type': 'text/html; charset=utf-8' });
      res.end(single);
    } else {
      res.writeHead(404).end();
    }
  });
  await new Promise((r) => server.listen(0, '127.0.0.1', r));
  t.after(() => new Promise((r) => server.close(r)));
  return `http://127.0.0.1:${server.address().port}/`;
}

test('the single page in an iframe sandboxed without storage calculates and says its work is not stored', async (t) => {
  const url = await serveSandboxed(t, 'allow-scripts allow-downloads');
  const context = await newContext(browser);
  const page = await context.newPage();
  const errors = [];
  page.on('pageerror', (e) => errors.push(e.message));
  t.after(() => context.close());
  await page.goto(url);
  const frame = page.frameLocator('#calc');
  await frame.getByTestId('param-scale').waitFor();
  assert.match(await frame.getByTestId('param-scale').innerText(), /1\.000012917551/);
  assert.match(await frame.getByTestId('notice-unavailable').innerText(), /cannot store your work here/);
  // Still usable: typing recomputes.
  const ids = paper.ids.map((id) => `s-${id}`);
  await frame.getByTestId('points-a').fill(pointList(ids, paper.a));
  await frame.getByTestId('points-b').fill(pointList(ids, paper.b));
  await eventually(async () => assert.match(await frame.getByTestId('residual-table').innerText(), /s-8/));
  assert.match(await frame.getByTestId('param-scale').innerText(), /1\.000012917551/);
  assert.deepEqual(errors, []);
  assert.ok(SINGLE_URL.startsWith('file://'));
});

test('the single page in an iframe sandboxed with allow-scripts only (an opaque origin) runs its engine in a worker', async (t) => {
  const url = await serveSandboxed(t, 'allow-scripts');
  const context = await newContext(browser);
  const page = await context.newPage();
  const errors = [];
  const workers = [];
  page.on('pageerror', (e) => errors.push(e.message));
  page.on('worker', (w) => workers.push(w));
  t.after(() => context.close());
  await page.goto(url);
  const frame = page.frameLocator('#calc');
  assert.equal(await page.frames().find((f) => f !== page.mainFrame()).evaluate(() => origin), 'null', 'the frame is not of an opaque origin');
  await eventually(async () => assert.match(await frame.getByTestId('param-scale').innerText(), /1\.000012917551/), 10_000);
  // The worker was started from the frame's own script as a blob: URL of the opaque origin, and
  // it is the engine's; the page-thread fallback would say so in a notice.
  assert.equal(workers.length, 1, `workers: ${workers.map((w) => w.url())}`);
  assert.match(workers[0].url(), /^blob:null\//);
  assert.equal(await workers[0].evaluate(() => self.name), 'procrustes-engine');
  assert.equal(await frame.getByTestId('notice-no-worker').count(), 0);
  // A refit goes through the worker too.
  await frame.getByRole('checkbox', { name: 'Use point 8 in the fit' }).uncheck();
  await eventually(async () => assert.match(await frame.getByTestId('stat-n').innerText(), /8 \/ 9/));
  assert.doesNotMatch(await frame.getByTestId('param-scale').innerText(), /1\.000012917551/);
  assert.equal(await frame.getByTestId('notice-no-worker').count(), 0);
  assert.equal(workers.length, 1);
  assert.deepEqual(errors, []);
});
