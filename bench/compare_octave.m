% GNU Octave's side of bench/compare: the tasks of bench_compare.c, the way
% an Octave user does them (control package: ss, c2d, freqresp, step,
% lsim, isctrb, isobsv).
%
%   octave-cli bench/compare_octave.m OUT_DIR [REPEATS [BUDGET_S]]
%
% Run from the repository root. Writes OUT_DIR/times.csv and
% OUT_DIR/<task>.txt in the layout of bench_compare.c. The Kiwi model is
% built from the parameter file by tests/reference/kiwi_common.m.
1;
pkg load control
source('tests/reference/kiwi_common.m');

function write_rows(out, task, rows)
  fid = fopen(fullfile(out, [task '.txt']), 'w');
  for k = 1:size(rows, 1)
    fprintf(fid, '%.17g ', rows(k, 1:end-1));
    fprintf(fid, '%.17g\n', rows(k, end));
  end
  fclose(fid);
end

function rows = markov_rows(sys)
  [Ad, Bd, Cd, Dd] = ssdata(sys);
  rows = {Ad, Dd, Cd * Bd, Cd * Ad * Bd};
end

function write_cells(out, task, blocks)
  fid = fopen(fullfile(out, [task '.txt']), 'w');
  for b = 1:numel(blocks)
    X = blocks{b};
    for k = 1:size(X, 1)
      fprintf(fid, '%.17g ', X(k, 1:end-1));
      fprintf(fid, '%.17g\n', X(k, end));
    end
  end
  fclose(fid);
end

args = argv();
out = args{1};
repeats = 21; budget = 5;
if numel(args) > 1, repeats = str2double(args{2}); end
if numel(args) > 2, budget = str2double(args{3}); end
printf('GNU Octave %s (control %s)\n', OCTAVE_VERSION, pkg('describe', 'control'){1}.version);
times = fopen(fullfile(out, 'times.csv'), 'w');
fprintf(times, 'task,median_s,runs\n');

ts = 1e-3; f = [0.5 0.8 1.3];
w = 10 .^ (-1 + 6 * (0:999) / 999);
t = (0:100000) * 1e-4;
k = (0:999999)';
u = 12 * sin(2 * pi * k * ts * f);
n_robots = 1024; batch_steps = 1000;
scale = 1 + (0:n_robots - 1)' / n_robots;          % robots x 1
tasks = {'model', 'zoh', 'tustin', 'freqresp', 'step', 'dsteps', 'ctrb_obsv', ...
         'lqr', 'dlqr', 'margin', 'bode', 'batch'};
results = struct();
for n = 1:numel(tasks)
  name = tasks{n};
  seconds = [];
  while numel(seconds) < repeats && (numel(seconds) < 3 || sum(seconds) < budget)
    start = tic;
    switch name
      case 'model'
        p = read_params('params/ethon.csv');
        [A, B, C, D] = kiwi_matrices(p);
        r = ss(A, B, C, D);
      case 'zoh'
        r = c2d(results.model, ts, 'zoh');
      case 'tustin'
        r = c2d(results.model, ts, 'tustin');
      case 'freqresp'
        r = freqresp(results.model, w);          % 12 x 3 x 1000
      case 'step'
        r = step(results.model, t);              % 100001 x 12 x 3
      case 'dsteps'
        r = lsim(results.zoh, u);                % 10^6 x 12
      case 'ctrb_obsv'
        r = zeros(2, 2);
        robots = {results.model, kiwi_ss(read_params('params/robotino.csv'))};
        for q = 1:2
          r(q, :) = [isctrb(robots{q}), isobsv(robots{q})];
        end
      case 'lqr'
        [K, S] = lqr(results.model, eye(9), eye(3));
        r = {K, S};
      case 'dlqr'
        [K, S] = lqr(results.zoh, eye(9), eye(3));   % discrete: dlqr's
        r = {K, S};
      case 'margin'
        if numel(seconds) == 0                        % made before the clock
          kp = 3000;
          PI = ss(zeros(3), eye(3), 10 * kp * eye(3), kp * eye(3));
          loop = c2d(results.model * PI, ts, 'zoh')(4, 1);
          start = tic;
        end
        [gm, pm, wcg, wcp] = margin(loop);
        r = [gm; pm; wcg; wcp];
      case 'bode'                                % bode takes SISO only
        H = freqresp(results.model, w);          % 12 x 3 x 1000
        r = {20 * log10(abs(H)), unwrap(arg(H), [], 3) * 180 / pi};
      case 'batch'                               % every robot at once
        [Ad, Bd, Cd, Dd] = ssdata(results.zoh);
        X = zeros(n_robots, 9);
        for q = 0:batch_steps - 1
          U = scale * (12 * sin(2 * pi * f * q * ts));   % robots x 3
          Y = X * Cd' + U * Dd';
          X = X * Ad' + U * Bd';
        end
        r = Y;
    end
    seconds(end + 1) = toc(start);
  end
  results.(name) = r;
  fprintf(times, '%s,%.9g,%d\n', name, median(seconds), numel(seconds));
  printf('  %-10s %12.3e s (median of %d)\n', name, median(seconds), numel(seconds));
end
fclose(times);

[A, B, C, D] = ssdata(results.model);
write_cells(out, 'model', {A, B, C, D});
write_cells(out, 'zoh', markov_rows(results.zoh));
write_cells(out, 'tustin', markov_rows(results.tustin));
H = results.freqresp;
rows = zeros(72, 1000);
for i = 1:12
  for j = 1:3
    pair = (i - 1) * 3 + j;
    rows(2 * pair - 1, :) = real(squeeze(H(i, j, :)))';
    rows(2 * pair, :) = imag(squeeze(H(i, j, :)))';
  end
end
write_rows(out, 'freqresp', rows);
Y = results.step;
rows = zeros(36, 1001);
for j = 1:3
  for i = 1:12
    rows((j - 1) * 12 + i, :) = Y(1:100:end, i, j)';
  end
end
write_rows(out, 'step', rows);
Y = results.dsteps;
write_rows(out, 'dsteps', Y(1:1000:end, :)');
write_rows(out, 'ctrb_obsv', results.ctrb_obsv);
write_cells(out, 'lqr', results.lqr);
write_cells(out, 'dlqr', results.dlqr);
write_rows(out, 'margin', results.margin);
rows = zeros(72, 1000);
for i = 1:12
  for j = 1:3
    pair = (i - 1) * 3 + j;
    rows(2 * pair - 1, :) = squeeze(results.bode{1}(i, j, :))';
    rows(2 * pair, :) = squeeze(results.bode{2}(i, j, :))';
  end
end
write_rows(out, 'bode', rows);
write_rows(out, 'batch', results.batch');
