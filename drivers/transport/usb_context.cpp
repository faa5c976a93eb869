// The libusb context's event thread and hot-plug departures.
#include "drivers/transport/usb_context.hpp"

#include <string>
#include <system_error>

namespace handd::drivers::transport {

std::shared_ptr<UsbContext> UsbContext::instance() {
    // Created on first use, kept for the process (libusb_init is not cheap, and the event
    // thread must outlive every open device).
    static std::mutex mutex;
    static std::shared_ptr<UsbContext> context;
    std::lock_guard lock(mutex);
    if (!context)
        context.reset(new UsbContext());
    return context;
}

UsbContext::UsbContext() {
    const int rc = libusb_init(&ctx_);
    if (rc != 0)
        throw std::system_error(std::make_error_code(std::errc::no_such_device),
                                std::string("libusb_init: ") + libusb_strerror(rc));
    if (libusb_has_capability(LIBUSB_CAP_HAS_HOTPLUG)) {
        if (libusb_hotplug_register_callback(
                ctx_, LIBUSB_HOTPLUG_EVENT_DEVICE_LEFT, LIBUSB_HOTPLUG_NO_FLAGS,
                LIBUSB_HOTPLUG_MATCH_ANY, LIBUSB_HOTPLUG_MATCH_ANY, LIBUSB_HOTPLUG_MATCH_ANY,
                &UsbContext::onHotplug, this, &hotplug_handle_) != LIBUSB_SUCCESS)
            hotplug_handle_ = 0; // transfers still end with NO_DEVICE: only slower to notice
    }
    thread_ = std::thread([this] { run(); });
}

UsbContext::~UsbContext() {
    {
        std::lock_guard lock(mutex_);
        stop_ = true;
    }
    libusb_interrupt_event_handler(ctx_);
    thread_.join();
    if (hotplug_handle_ != 0)
        libusb_hotplug_deregister_callback(ctx_, hotplug_handle_);
    libusb_exit(ctx_);
}

void UsbContext::run() {
    for (;;) {
        {
            std::lock_guard lock(mutex_);
            if (stop_)
                return;
        }
        timeval tv{0, 100000};
        libusb_handle_events_timeout_completed(ctx_, &tv, nullptr);
    }
}

int LIBUSB_CALL UsbContext::onHotplug(libusb_context*, libusb_device* device,
                                      libusb_hotplug_event event, void* self) {
    auto* context = static_cast<UsbContext*>(self);
    if (event != LIBUSB_HOTPLUG_EVENT_DEVICE_LEFT)
        return 0;
    std::lock_guard lock(context->mutex_);
    for (auto& [id, watcher] : context->watchers_)
        if (watcher.first == device)
            watcher.second();
    return 0; // stay registered
}

std::uint64_t UsbContext::watch(libusb_device* device, Departure on_departure) {
    std::lock_guard lock(mutex_);
    const std::uint64_t id = next_id_++;
    watchers_.emplace(id, std::make_pair(device, std::move(on_departure)));
    return id;
}

void UsbContext::unwatch(std::uint64_t id) {
    std::lock_guard lock(mutex_);
    watchers_.erase(id);
}

} // namespace handd::drivers::transport
