#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <string>

#include "absl/strings/str_format.h"
#include "commands.h"
#include "lcplan/artifact/artifact.h"
#include "lcplan/train/train.h"
#include "plot.h"
#include "progress.h"

namespace lcplan::train {
namespace {

absl::Status WriteCurveCsv(const std::string& path, const std::vector<train::EpochStats>& curve) {
  std::ofstream out(path);
  out << "epoch,train_loss,validation_loss,validation_control_duration_mse,validation_state_mse,"
         "learning_rate,elapsed_s\n";
  for (const train::EpochStats& e : curve) {
    out << absl::StrFormat("%d,%.8g,%.8g,%.8g,%.8g,%.6g,%.3f\n", e.epoch, e.train_loss,
                           e.validation_loss, e.validation_control_duration_mse,
                           e.validation_state_mse, e.learning_rate, e.elapsed_s);
  }
  out.close();
  if (!out) return absl::InternalError(absl::StrFormat("%s: cannot write", path));
  return absl::OkStatus();
}

// Losses on a log10 scale against the epoch.
absl::Status WriteCurvePng(const std::string& path, const std::vector<train::EpochStats>& curve,
                           const std::string& title) {
  image::Canvas canvas(720, 480);
  double lo = 1e9, hi = -1e9;
  std::vector<double> epochs, train, val, cd, st;
  for (const train::EpochStats& e : curve) {
    epochs.push_back(e.epoch);
    const auto lg = [](double v) { return std::log10(std::max(v, 1e-8)); };
    train.push_back(lg(e.train_loss));
    val.push_back(lg(e.validation_loss));
    cd.push_back(lg(e.validation_control_duration_mse));
    st.push_back(lg(e.validation_state_mse));
    for (double v : {train.back(), val.back(), cd.back(), st.back()}) {
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
  }
  if (curve.empty() || !(hi > lo)) hi = lo + 1;
  Axes axes(&canvas, 90, 50, 600, 370, 1, std::max(2.0, epochs.empty() ? 2.0 : epochs.back()),
            std::floor(lo) + 0.0, std::ceil(hi) + 0.0);  // + 0.0: no "-0" label
  axes.Frame(title, "epoch", "log10 loss");
  axes.Polyline(epochs, train, image::colors::kBlue);
  axes.Polyline(epochs, val, image::colors::kRed);
  axes.Polyline(epochs, cd, image::colors::kGreen, 1.0);
  axes.Polyline(epochs, st, image::colors::kOrange, 1.0);
  Legend(&canvas, 90, 458,
         {{image::colors::kBlue, "train"},
          {image::colors::kRed, "validation"},
          {image::colors::kGreen, "val ctrl+dur"},
          {image::colors::kOrange, "val state"}});
  return canvas.Write(path);
}

std::vector<int> ParseHidden(const std::string& s) {
  std::vector<int> out;
  size_t pos = 0;
  while (pos < s.size()) {
    const size_t comma = s.find(',', pos);
    out.push_back(std::stoi(s.substr(pos, comma - pos)));
    if (comma == std::string::npos) break;
    pos = comma + 1;
  }
  return out;
}

}  // namespace

void AddTrainCommand(CLI::App& app, TrainArgs& a) {
  CLI::App* cmd = app.add_subcommand("train", "Train the controller network on a dataset");
  cmd->add_option("--data", a.data, "dataset file from datagen (*.lcd)")->required();
  cmd->add_option("-o,--output", a.output, "model file to write (*.lcm)")->required();
  cmd->add_option("--robot", a.robot_file,
                  "robot file the dataset must have been generated for (checked; fills in the "
                  "footprint of datasets written before they recorded it)");
  cmd->add_option("--seed", a.options.seed, "random seed (split, init, shuffling)");
  cmd->add_option("--epochs", a.options.max_epochs, "maximum epochs");
  cmd->add_option("--batch", a.options.batch_size, "minibatch size");
  cmd->add_option("--lr", a.options.learning_rate, "Adam learning rate");
  cmd->add_option("--patience", a.options.patience_epochs, "early stopping patience, epochs");
  cmd->add_option("--plateau", a.options.plateau_epochs, "halve the learning rate after, epochs");
  cmd->add_option("--validation-share", a.options.validation_share, "held-out share");
  cmd->add_option("--state-weight", a.options.state_loss_weight,
                  "weight of the state MSE through the dynamics (0: off)");
  cmd->add_option("--hidden", a.hidden, "hidden sizes, e.g. 64,32 (default: the paper's)");
  cmd->add_option("--curve-csv", a.curve_csv, "training curve CSV (default: OUTPUT.curve.csv)");
  cmd->add_option("--curve-png", a.curve_png,
                  "training curve picture, PNG or SVG by extension (default: OUTPUT.curve.png)");
  cmd->add_option("--progress-interval-s", a.progress_interval_s,
                  "when stderr is not a terminal: a progress line (epoch, losses, elapsed, ETA) "
                  "at most every this many seconds; 0: every epoch")
      ->check(CLI::NonNegativeNumber);
  cmd->add_flag("--json", a.json, "print one JSON line of results");
}

// The dataset of --data, with the robot of --robot when given (AdoptDatasetRobot).
absl::Status LoadTrainingData(const TrainArgs& a, v1::ControlDataset* data) {
  if (absl::Status s = artifact::ReadArtifact(a.data, data); !s.ok()) return s;
  if (a.robot_file.empty()) return absl::OkStatus();
  absl::StatusOr<RobotDescription> robot = LoadRobotFile(a.robot_file);
  return robot.ok() ? AdoptDatasetRobot(*robot, a.data, data) : robot.status();
}

// The model, then its training curve as CSV and as a picture.
absl::Status WriteTrainingOutputs(const TrainArgs& a, const train::TrainResult& r,
                                  const std::string& csv, const std::string& png) {
  if (absl::Status s = artifact::WriteArtifact(a.output, r.model); !s.ok()) return s;
  if (absl::Status s = WriteCurveCsv(csv, r.curve); !s.ok()) return s;
  return WriteCurvePng(png, r.curve, absl::StrFormat("training %s", a.output));
}

int RunTrain(TrainArgs& a, const std::string& command_line) {
  v1::ControlDataset data;
  if (absl::Status s = LoadTrainingData(a, &data); !s.ok()) return Fail("train", s);
  try {
    if (!a.hidden.empty()) a.options.hidden = ParseHidden(a.hidden);
  } catch (const std::exception&) {
    std::fprintf(stderr,
                 "lcplan-train train: --hidden must be comma-separated integers, not '%s'\n",
                 a.hidden.c_str());
    return 2;
  }
  a.options.command = command_line;
  // Early stopping may end training before max_epochs: the ETA is an upper bound.
  ProgressBar bar("train", a.progress_interval_s, /*eta_upper_bound=*/true);
  int best_epoch = 0;
  double best_loss = std::numeric_limits<double>::infinity();
  a.options.on_epoch = [&](const train::EpochStats& e) {
    if (e.validation_loss < best_loss) {  // TrainController's rule for the epoch it keeps
      best_loss = e.validation_loss;
      best_epoch = e.epoch;
    }
    bar.Update(static_cast<double>(e.epoch) / a.options.max_epochs,
               absl::StrFormat("epoch %d/%d train %.4g val %.4g (cd %.4g state %.4g) lr %.2g "
                               "best %d",
                               e.epoch, a.options.max_epochs, e.train_loss, e.validation_loss,
                               e.validation_control_duration_mse, e.validation_state_mse,
                               e.learning_rate, best_epoch));
  };
  absl::StatusOr<train::TrainResult> r = train::TrainController(data, a.options);
  bar.Finish();
  if (!r.ok()) return Fail("train", r.status());
  const std::string csv = a.curve_csv.empty() ? a.output + ".curve.csv" : a.curve_csv;
  const std::string png = a.curve_png.empty() ? a.output + ".curve.png" : a.curve_png;
  if (absl::Status s = WriteTrainingOutputs(a, *r, csv, png); !s.ok()) return Fail("train", s);
  const v1::TrainingInfo& t = r->model.training();
  int params = 0;
  for (const v1::DenseLayer& l : r->model.layers()) params += l.weights_size() + l.bias_size();
  if (a.json) {
    Json j;
    j["output"] = a.output;
    j["parameters"] = params;
    j["epochs"] = t.epochs();
    j["best_epoch"] = t.best_epoch();
    j["train_examples"] = t.train_examples();
    j["validation_examples"] = t.validation_examples();
    j["train_loss"] = t.train_loss();
    j["validation_loss"] = t.validation_loss();
    j["control_duration_mse"] = t.control_duration_mse();
    j["state_mse"] = t.state_mse();
    j["combined_mse"] = t.combined_mse();
    j["elapsed_s"] = t.elapsed_s();
    j["curve_csv"] = csv;
    j["curve_png"] = png;
    PrintJsonLine(j);
  } else {
    absl::PrintF(
        "train: %d parameters, %d epochs (best %d), validation cd %.4g state %.4g "
        "combined %.4g in %.1f s -> %s\n",
        params, t.epochs(), t.best_epoch(), t.control_duration_mse(), t.state_mse(),
        t.combined_mse(), t.elapsed_s(), a.output);
  }
  return 0;
}

}  // namespace lcplan::train
