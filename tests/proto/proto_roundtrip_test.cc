// Every message of the public API and of the artifacts survives a serialise/parse round trip with
// every field set, so the schema compiles into working code and nothing is lost on the wire.
#include <gtest/gtest.h>

#include <google/protobuf/descriptor.h>
#include <google/protobuf/message.h>
#include <google/protobuf/reflection.h>
#include <google/protobuf/util/message_differencer.h>

#include "lcplan/v1/artifacts.pb.h"
#include "lcplan/v1/planner.pb.h"

namespace {

using google::protobuf::Descriptor;
using google::protobuf::FieldDescriptor;
using google::protobuf::Message;
using google::protobuf::Reflection;

// Sets every field of `m` (recursing into sub-messages to `depth`) to a distinctive value.
void FillAll(Message* m, int depth, int* counter) {
  const Descriptor* d = m->GetDescriptor();
  const Reflection* r = m->GetReflection();
  for (int i = 0; i < d->field_count(); ++i) {
    const FieldDescriptor* f = d->field(i);
    if (f->containing_oneof() != nullptr && f->index_in_oneof() != 0) continue;
    const int v = ++*counter;
    const bool rep = f->is_repeated();
    switch (f->cpp_type()) {
      case FieldDescriptor::CPPTYPE_DOUBLE:
        rep ? r->AddDouble(m, f, v + 0.25) : r->SetDouble(m, f, v + 0.25);
        break;
      case FieldDescriptor::CPPTYPE_FLOAT:
        rep ? r->AddFloat(m, f, v + 0.5f) : r->SetFloat(m, f, v + 0.5f);
        break;
      case FieldDescriptor::CPPTYPE_INT32:
        rep ? r->AddInt32(m, f, -v) : r->SetInt32(m, f, -v);
        break;
      case FieldDescriptor::CPPTYPE_INT64:
        rep ? r->AddInt64(m, f, -v) : r->SetInt64(m, f, -v);
        break;
      case FieldDescriptor::CPPTYPE_UINT32:
        rep ? r->AddUInt32(m, f, v) : r->SetUInt32(m, f, v);
        break;
      case FieldDescriptor::CPPTYPE_UINT64:
        rep ? r->AddUInt64(m, f, v) : r->SetUInt64(m, f, v);
        break;
      case FieldDescriptor::CPPTYPE_BOOL:
        rep ? r->AddBool(m, f, true) : r->SetBool(m, f, true);
        break;
      case FieldDescriptor::CPPTYPE_STRING:
        rep ? r->AddString(m, f, "s" + std::to_string(v))
            : r->SetString(m, f, "s" + std::to_string(v));
        break;
      case FieldDescriptor::CPPTYPE_ENUM: {
        const auto* e = f->enum_type()->value(f->enum_type()->value_count() - 1);
        rep ? r->AddEnum(m, f, e) : r->SetEnum(m, f, e);
        break;
      }
      case FieldDescriptor::CPPTYPE_MESSAGE:
        if (depth > 0)
          FillAll(rep ? r->AddMessage(m, f) : r->MutableMessage(m, f), depth - 1, counter);
        break;
    }
  }
}

void ExpectRoundTrip(const Message& prototype) {
  std::unique_ptr<Message> original(prototype.New());
  int counter = 0;
  FillAll(original.get(), 4, &counter);
  const std::string bytes = original->SerializeAsString();
  std::unique_ptr<Message> parsed(prototype.New());
  ASSERT_TRUE(parsed->ParseFromString(bytes)) << prototype.GetTypeName();
  EXPECT_TRUE(google::protobuf::util::MessageDifferencer::Equals(*original, *parsed))
      << prototype.GetTypeName();
  EXPECT_EQ(counter > 0, prototype.GetDescriptor()->field_count() > 0);
}

TEST(ProtoRoundTripTest, EveryMessageOfThePublicApi) {
  const auto* file = lcplan::v1::PlanRequest::descriptor()->file();
  ASSERT_GT(file->message_type_count(), 15);
  for (int i = 0; i < file->message_type_count(); ++i) {
    const Message* proto =
        google::protobuf::MessageFactory::generated_factory()->GetPrototype(file->message_type(i));
    ExpectRoundTrip(*proto);
  }
}

TEST(ProtoRoundTripTest, EveryArtifactMessage) {
  const auto* file = lcplan::v1::MapBundle::descriptor()->file();
  ASSERT_GT(file->message_type_count(), 8);
  for (int i = 0; i < file->message_type_count(); ++i) {
    const Message* proto =
        google::protobuf::MessageFactory::generated_factory()->GetPrototype(file->message_type(i));
    ExpectRoundTrip(*proto);
  }
}

TEST(ProtoRoundTripTest, PlanProgressOneofKeepsTheFinalResponse) {
  lcplan::v1::PlanProgress progress;
  progress.mutable_final()->set_outcome(lcplan::v1::OUTCOME_CANCELLED);
  progress.mutable_final()->mutable_statistics()->set_first_solution_s(0.0);
  lcplan::v1::PlanProgress parsed;
  ASSERT_TRUE(parsed.ParseFromString(progress.SerializeAsString()));
  EXPECT_EQ(parsed.kind_case(), lcplan::v1::PlanProgress::kFinal);
  EXPECT_EQ(parsed.final().outcome(), lcplan::v1::OUTCOME_CANCELLED);
  // An explicitly set optional zero is distinguishable from unset.
  EXPECT_TRUE(parsed.final().statistics().has_first_solution_s());
  EXPECT_FALSE(parsed.final().statistics().has_first_solution_iteration());
}

}  // namespace
