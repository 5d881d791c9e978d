// The mission's state and reason in plain words, for the rider.

const REASONS = [
  [/yielding|making way/i, 'making way for someone walking this way'],
  [/person|people|someone|pedestrian/i, 'someone is in the way'],
  [/obstacle|blocked|collision|in the way/i, 'something is in the way'],
  [/no path|no_path|unreachable|corridor/i, 'there is no free way there'],
  [/locali[sz]|does not know where/i, 'the chair does not know where it is'],
  [/stale|too old/i, 'the sensors are not answering'],
];

function plainReason(code, message) {
  const text = `${code || ''} ${message || ''}`;
  for (const [re, words] of REASONS) if (re.test(text)) return words;
  return (message || code || '').replace(/\.$/, '').replace(/ You have control$/, '').toLowerCase();
}

// goal: the "goal" topic ({mission, goal: {name}, failure}); lastEvent: the newest of "events".
export function missionWords(goal, lastEvent) {
  const name = goal?.goal?.name || 'the chosen place';
  // The door mission's goal is named "through the door": "Going through the door".
  const door = /^through /.test(name);
  switch (goal?.mission) {
    case 'planning': return { text: `Finding the way ${door ? '' : 'to '}${name}…`, tone: 'busy' };
    case 'driving': return { text: `Going ${door ? '' : 'to '}${name}`, tone: 'busy' };
    case 'waiting':
      return { text: `Waiting: ${plainReason(lastEvent?.code, lastEvent?.message) || 'the way is blocked'}`, tone: 'warn' };
    case 'recovering': return { text: `Backing up a little to find another way ${door ? '' : 'to '}${name}`, tone: 'warn' };
    case 'arrived': return { text: door ? 'Through the door.' : `Arrived at ${name}`, tone: 'good' };
    case 'failed':
      return { text: `${door ? "Can't go" : "Can't reach"} ${name}: ${plainReason(goal.failure?.code, goal.failure?.message)}. You have control.`, tone: 'bad' };
    case 'cancelled': return { text: 'Cancelled. Choose where to go.', tone: 'info' };
    case 'stopped': return { text: 'Stopped.', tone: 'bad' };
    default: return { text: 'Ready. Choose where to go.', tone: 'info' };
  }
}

// A small picture for a destination by its name.
export function placeIcon(name) {
  const n = name.toLowerCase();
  const icons = [
    [/kitchen|dining|food|café|cafe/, '🍽️'], [/bath|toilet|wc|shower/, '🚻'], [/bed|sleep/, '🛏️'],
    [/living|lounge|sofa|tv/, '🛋️'], [/door|entrance|exit|front/, '🚪'], [/office|desk|study/, '💼'],
    [/garden|terrace|outside/, '🌳'], [/reception|lobby|hall/, '🛎️'], [/lift|elevator/, '🛗'],
  ];
  for (const [re, icon] of icons) if (re.test(n)) return icon;
  return '📍';
}

// Remaining length of a path ([x, y, yaw] poses) from the point nearest to (x, y), m.
export function remainingLength(poses, x, y) {
  if (!poses?.length) return 0;
  let best = 0, bestD = Infinity;
  for (let i = 0; i < poses.length; i++) {
    const d = Math.hypot(poses[i][0] - x, poses[i][1] - y);
    if (d < bestD) { bestD = d; best = i; }
  }
  let len = bestD;
  for (let i = best + 1; i < poses.length; i++) {
    len += Math.hypot(poses[i][0] - poses[i - 1][0], poses[i][1] - poses[i - 1][1]);
  }
  return len;
}
