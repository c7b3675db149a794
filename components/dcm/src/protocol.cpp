#include "mavi/dcm/protocol.hpp"

namespace mavi::dcm {

std::string to_string(Instruction instruction) {
  switch (instruction) {
    case Instruction::kPing:
      return "ping";
    case Instruction::kRead:
      return "read";
    case Instruction::kWrite:
      return "write";
    case Instruction::kRegWrite:
      return "reg_write";
    case Instruction::kAction:
      return "action";
    case Instruction::kFactoryReset:
      return "factory_reset";
    case Instruction::kReboot:
      return "reboot";
    case Instruction::kClear:
      return "clear";
    case Instruction::kStatus:
      return "status";
    case Instruction::kSyncRead:
      return "sync_read";
    case Instruction::kSyncWrite:
      return "sync_write";
    case Instruction::kBulkRead:
      return "bulk_read";
    case Instruction::kBulkWrite:
      return "bulk_write";
  }
  return "instruction 0x" + std::to_string(static_cast<int>(instruction));
}

std::string to_string(ErrorNumber error) {
  switch (error) {
    case ErrorNumber::kNone:
      return "no error";
    case ErrorNumber::kResultFail:
      return "result fail";
    case ErrorNumber::kInstruction:
      return "instruction error";
    case ErrorNumber::kCrc:
      return "CRC error";
    case ErrorNumber::kDataRange:
      return "data range error";
    case ErrorNumber::kDataLength:
      return "data length error";
    case ErrorNumber::kDataLimit:
      return "data limit error";
    case ErrorNumber::kAccess:
      return "access error";
  }
  return "error number " + std::to_string(static_cast<int>(error));
}

}  // namespace mavi::dcm
