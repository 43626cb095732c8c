% Octave's n4sid / moesp (control package, SLICOT IB01AD/IB01BD/IB01CD) on the
% data sets the sloop identification benchmark uses: time per call and the
% NRMSE fit of the output simulated from the returned x0.
% Usage: octave --no-gui ident_peers.m <data_dir> [reps]
pkg load control
args = argv();
ddir = args{1};
reps = 20;
if numel(args) > 1, reps = str2double(args{2}); end
cases = { 'slicot/ib01_example.csv', 1, 4, 15;
          'daisy/robot_arm.csv',     1, 4, 0;
          'daisy/cd_player_arm.csv', 2, 8, 0 };
names = { 'ib01', 'robot_arm', 'cd_player' };
for c = 1:rows(cases)
  file = fullfile(ddir, cases{c,1});
  if ~exist(file, 'file'), printf('SKIPPED %s\n', file); continue; end
  d = dlmread(file, ',', 1, 0);
  m = cases{c,2}; n = cases{c,3}; s = cases{c,4};
  u = d(:, 1:m); y = d(:, m+1:end);
  dat = iddata(y, u, 1);
  for meth = {'n4sid', 'moesp'}
    f = str2func(meth{1});
    if s > 0, call = @() f(dat, n, 's', s); else call = @() f(dat, n); end
    [sys, x0] = call();   % warm-up
    t = zeros(reps, 1);
    for r = 1:reps
      tic; [sys, x0] = call(); t(r) = toc;
    end
    yh = lsim(sys, u, [], x0);
    fit = 100 * (1 - sqrt(sum((y - yh).^2)) ./ sqrt(sum((y - mean(y)).^2)));
    printf('octave %s %s order=%d median_s=%.6g fit=%s\n', meth{1}, names{c}, n, median(t), ...
           sprintf('%.3f ', fit));
  end
end
